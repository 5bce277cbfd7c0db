"""Long formulas broken into lines at whole terms (helpers.ui.latex: split_lines, long_sum_latex, displays,
vector_latex), checked against sympy's own one-line printing of the same expression."""
import re

import pytest
import sympy as sp

from helpers.ui.latex import (LINE_WIDTH, displays, entries_display, entries_latex, latex, long_sum_latex, signed_terms, split_inline,
                              split_lines, split_tex, tex_width, vector_latex)

q = sp.symbols("q1:5", real=True)
qd = sp.symbols("qd1:5", real=True)
m = sp.symbols("m1:5", positive=True)


def one_line(block: str) -> str:
    """An aligned block read back as one line: the line breaks and the alignment marks removed."""
    body = block.replace(r"\begin{aligned}", "").replace(r"\end{aligned}", "")
    body = re.sub(r"\\\\ &\\quad", "", body).replace("&=", "=")
    return " ".join(body.split())


def long_T():
    """A kinetic energy of the size of exam 2025's T_4 (about 160 characters printed)."""
    return sum(m[i] * qd[j] ** 2 * sp.cos(q[1]) ** 2 / 2 + m[i] * qd[i] * qd[j] * sp.sin(q[i] + q[j])
               for i in range(3) for j in range(i + 1, 4))


def test_printed_width_counts_glyphs_not_markup():
    assert tex_width("x") == 1
    assert tex_width(r"\rho") == 1
    assert tex_width(r"\frac{a}{bcd}") == 3            # the wider of numerator and denominator
    assert tex_width("x_{12}") == pytest.approx(1 + 0.7 * 2)
    assert tex_width(r"\left(\boldsymbol{q}\right)") == 3
    assert tex_width("a + b") == pytest.approx(3.6)


def test_a_long_sum_reads_as_sympys_one_line_form_and_each_line_fits():
    T = long_T()
    block = long_sum_latex("T_4", T, q)
    assert block.startswith(r"\begin{aligned}")
    assert one_line(block) == " ".join(f"T_4 = {latex(T, q)}".split())   # same terms, same order, same signs
    lines = block.split(r"\\")
    assert len(lines) >= 3
    for line in lines:
        assert tex_width(line.replace(r"\begin{aligned}", "").replace(r"\end{aligned}", "")) <= LINE_WIDTH + 6


def test_negative_terms_keep_their_sign_at_a_break():
    x = sp.Symbol("x")
    expr = sum((-1) ** k * sp.Symbol(f"a_{k}") * x ** k for k in range(12))
    block = long_sum_latex("f", expr, q, width=20)
    assert one_line(block) == " ".join(f"f = {latex(expr, q)}".split())
    assert r"\\ &\quad - " in block and r"\\ &\quad + " in block


def test_a_short_formula_stays_on_one_line():
    assert long_sum_latex("M_{12}", m[1] * sp.cos(q[1]), q) == f"M_{{12}} = {latex(m[1] * sp.cos(q[1]), q)}"
    assert split_lines("V", ["a", ("-", "b")]) == "V = a - b"
    assert signed_terms(-m[0] + m[1], q) == [("-", "m_{1}"), ("+", "m_{2}")]


def test_a_term_wider_than_a_line_gets_a_line_of_its_own():
    block = split_lines("y", ["a", "b" * 80, "c"], width=10)
    assert block.count(r"\\") == 2


@pytest.mark.parametrize("terms", [[], ["a", ("*", "b")], ["a", ""]])
def test_bad_terms_are_refused_with_the_formula_named(terms):
    with pytest.raises(ValueError, match="of 'y'"):
        split_lines("y", terms)


def test_a_wide_vector_becomes_a_column_and_a_wide_matrix_its_entries():
    short = sp.Matrix([qd[0], 0, qd[1]])
    assert vector_latex("v", short, q) == (f"v = {latex(short, q)}", True)
    wide = sp.Matrix([long_T(), qd[0], m[0] * qd[1]])
    tex, inline = vector_latex("v", wide, q)
    assert not inline and r"\begin{pmatrix}" in tex
    A = sp.Matrix([[long_T(), m[0]], [m[0], m[1]]])
    entries = displays(r"\boldsymbol M", "M", A, q)
    assert [re.split(r" &?= ", e.replace(r"\begin{aligned} ", ""))[0] for e in entries] == ["M_{11}", "M_{12}", "M_{22}"]
    assert displays("B", "B", sp.Matrix([[m[0], 0], [0, m[1]]]), q) == [f"B = {latex(sp.Matrix([[m[0], 0], [0, m[1]]]), q)}"]


def test_a_written_formula_is_split_between_its_top_level_terms_only():
    tex = (r"T = \frac{m_{1} \dot{q}_{1}^{2}}{2} + m_{2} \left(a_{1} + b_{2} + c_{3}\right) q_{2} - d_{c2} m_{2} q_{2} \dot{q}_{1}"
           r" + I_{c2} \dot{q}_{2}^{2} - (x_{1} - y_{2}) z_{3} + m_{3} q_{3}^{2} \dot{q}_{3}^{2} + m_{4} \dot{q}_{4}")
    block = split_tex(tex, width=30)
    assert one_line(block) == tex                      # nothing lost, nothing reordered
    assert block.count(r"\\") >= 2
    for kept in (r"\left(a_{1} + b_{2} + c_{3}\right)", "(x_{1} - y_{2})", r"\frac{m_{1} \dot{q}_{1}^{2}}{2}"):
        assert kept in block                          # a sum inside a term is never cut
    assert split_tex(tex) != tex and split_tex("a = b + c") == "a = b + c"


def test_relations_side_by_side_go_on_lines_of_their_own_and_outputs_lose_their_wrapper():
    a, b = "a = " + " + ".join(f"x_{{{k}}}" for k in range(12)), r"b = \left(\begin{matrix}1 & 0\\0 & 1\end{matrix}\right)"
    block = split_tex(rf"\begin{{split}}\displaystyle {a},\quad {b}\end{{split}}")
    assert block.startswith(r"\displaystyle \begin{gathered}") and block.endswith(r"\end{gathered}")
    assert b in block and r"\begin{split}" not in block
    lines = r"\begin{aligned} x &= " + " + ".join("y" * 5 for _ in range(20)) + r" \end{aligned}"
    assert split_tex(lines) == lines                   # already on lines: left alone
    assert split_tex("f(" + "+".join("x" * 8 for _ in range(20)) + ")") .startswith("f(")  # no top-level sum


def test_a_long_cell_of_the_printed_against_computed_table_is_broken_into_lines():
    from helpers.ui.latex import TABLE_CELL_WIDTH, table_cell

    T = long_T()
    cell = table_cell(T, q)
    assert cell.startswith(r"\begin{aligned} &") and one_line(cell.replace(r"\begin{aligned} &", "")) == \
        " ".join(latex(T, q).split())
    assert table_cell(m[0] * qd[0], q) == latex(m[0] * qd[0], q)
    assert r"\begin{pmatrix}" in table_cell(sp.Matrix([T, 0, 1]), q)
    assert TABLE_CELL_WIDTH < LINE_WIDTH


def test_a_long_tuple_is_written_as_the_column_it_is():
    a, b = "I_{1} + I_{2} + d_{1}^{2} m_{1} + m_{2} \\left(d_{2}^{2} + l_{1}^{2}\\right)", "I_{2} + d_{2}^{2} m_{2} + x_{1} y_{2} z_{3} w_{4}"
    assert split_tex(rf"\rho = \left({a},\ {b},\ d_{{2}} l_{{1}} m_{{2}}\right)") == \
        rf"\rho = \begin{{pmatrix}}{a} \\ {b} \\ d_{{2}} l_{{1}} m_{{2}}\end{{pmatrix}}"
    two = r"a = \left(b + c_{1}x_{2}y_{3}z_{4}w_{5}v_{6}u_{7}t_{8}\right) + \left(d_{1}x_{2}y_{3}z_{4}w_{5}v_{6}u_{7}t_{8}, e\right)"
    assert r"\begin{pmatrix}" not in split_tex(two)  # two groups side by side are not one tuple


def test_a_wide_matrix_is_one_block_of_its_entries_each_broken_at_whole_terms():
    short = sp.Matrix([qd[0], 0, qd[1]])
    assert entries_latex("v", "v", short, q) == r"v = \left(\dot{q}_{1},\ 0,\ \dot{q}_{2}\right)^T"
    A = sp.Matrix([[long_T(), -m[0] * sp.sin(q[1])], [-m[0] * sp.sin(q[1]), m[1]]])
    block = entries_latex(r"\boldsymbol M", "M", A, q)
    assert block.startswith(r"\begin{aligned} M_{11} &= ") and block.endswith(r"\end{aligned}")
    rows = block.removeprefix(r"\begin{aligned} ").removesuffix(r" \end{aligned}").split(r" \\ ")
    names = [r.split(" &= ")[0] for r in rows if " &= " in r]
    assert names == ["M_{11}", "M_{12}", "M_{22}"]  # symmetric: the upper triangle only
    assert r"M_{12} &= -m_{1} s_{2}" in block and r"M_{22} &= m_{2}" in block
    continued = [r for r in rows if r.startswith(r"&\quad")]
    assert continued and all(r[len(r"&\quad "):][0] in "+-" for r in continued)  # T's sum goes on over lines
    assert all(tex_width(r.split("&= ")[-1].removeprefix("&")) <= LINE_WIDTH for r in rows)
    m11 = " ".join([rows[0].split(" &= ")[1]] + [r.removeprefix(r"&\quad ") for r in continued])
    assert m11 == one_line(long_sum_latex("M_{11}", long_T(), q)).split(" = ", 1)[1]
    ac = entries_latex(r"\boldsymbol a", "a_{c2,%s}", sp.Matrix([long_T(), qd[0], 0]), q)
    assert r"a_{c2,1} &= " in ac and r"a_{c2,2} &= \dot{q}_{1}" in ac and r"a_{c2,3} &= 0" in ac


def test_a_long_inline_formula_is_cut_between_its_top_level_relations_only():
    tex = (r"\nabla H(\boldsymbol q) = \frac1n\left(\frac{q_i - \bar q_i}{(q_{M,i} - q_{m,i})^2}\right)_i"
           r" = (0.0265,\ -0.0239,\ 0.0212,\ -0.0358,\ -0.0212)")
    assert split_inline(tex) == [r"\nabla H(\boldsymbol q)",
                                 r"= \frac1n\left(\frac{q_i - \bar q_i}{(q_{M,i} - q_{m,i})^2}\right)_i",
                                 r"= (0.0265,\ -0.0239,\ 0.0212,\ -0.0358,\ -0.0212)"]
    assert split_inline("a = b") == ["a = b"]  # short: left whole
    nested = r"\left(" + " + ".join(f"x_{{{i}}} = y_{{{i}}}" for i in range(12)) + r"\right)"
    assert split_inline(nested) == [nested]  # every = inside the parentheses: nothing to cut


def test_a_displayed_formula_keeps_its_mathematics_as_text():
    """nbval compares a notebook's text outputs: the text of entries_display is the matrix itself."""
    q1, q2 = sp.symbols("q1 q2")
    shown = entries_display("p", "p", sp.Matrix([sp.cos(q1) + q2, 2 * q2]), (q1, q2))
    assert repr(shown) == "Matrix([[q2 + cos(q1)], [2*q2]])"
    assert shown._repr_latex_().startswith(r"$\displaystyle p = ")
    assert sp.sympify(repr(shown).removeprefix("Matrix(").removesuffix(")")) == [[sp.cos(q1) + q2], [2 * q2]]
