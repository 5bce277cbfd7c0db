"""Exercise 1: the printed-against-computed table finds exactly the three differences found by hand."""
import sympy as sp

from helpers.exams.june2024 import ex1 as E
from helpers.ui.latex import latex, pretty, same, short_trig


def test_comparisons_flag_exactly_the_hand_found_differences():
    differing = {r.name for group in E.comparisons().values() for r in group if not r.agree}
    # hand: ^1r_c1 sign convention; ^3v_c3 third entry has a3 for d_c3; Y_35 has c2 for c3
    assert differing == {"{}^{1}r_{c1}", "{}^{3}v_{c3}", "Y_{35}"}


def test_pretty_is_an_identity_and_short():
    q2, q3 = E.q2, E.q3
    e = sp.expand(sp.expand_trig(sp.cos(q2 + q3) ** 2))
    p = pretty(e)
    assert same(p, e) and p == sp.cos(q2 + q3) ** 2
    assert pretty(sp.expand(sp.expand_trig(2 * sp.cos(q2) * sp.cos(q2 + q3)))) == 2 * sp.cos(q2) * sp.cos(q2 + q3)


def test_short_names_and_same():
    assert short_trig(sp.cos(E.q2 + E.q3), E.q) == sp.Symbol("c_{23}")
    assert "c_{23}" in latex(sp.cos(E.q2 + E.q3) * E.qd1, E.q) and r"\dot{q}_{1}" in latex(E.qd1, E.q)
    assert same(sp.sin(E.q2) ** 2, 1 - sp.cos(E.q2) ** 2) and not same(sp.sin(E.q2), sp.cos(E.q2))


def test_multiline_and_column_latex_keep_every_term():
    import sympy as sp

    from helpers.ui.latex import column_latex, multiline_latex

    q = sp.symbols("q1:4", real=True)
    a, b, c = sp.symbols("a b c")
    block = multiline_latex("T", a + b - c, q, per_line=2)
    assert block.count(r"\\") == 1 and all(s in block for s in "abc")
    assert "- c" in block and "+ -" not in block
    col = column_latex(sp.Matrix([a, sp.cos(q[1] + q[2]), 0]), q)
    assert col.startswith(r"\begin{pmatrix}") and col.count(r"\\") == 2 and "c_{23}" in col
