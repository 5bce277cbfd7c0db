"""What the families of serial DH robots (ex1 dynamics by moving frames, ex5 Newton-Euler) share: the
words and formulas of a robot of ``helpers.robots.serial_chain`` (its DH table in Markdown, its inertias
in LaTeX, the inertia assumptions in words) and the short display form of an entry of its model."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from helpers.robots.serial_chain import Robot

#: alpha_i in {-pi/2, 0, pi/2} (``serial_chain.ALPHA``'s keys -1, 0, 1) as the data files write it.
ALPHA_TEXT = {-1: "-pi/2", 0: "0", 1: "pi/2"}

#: The gravity constant g0 of the statements (gravity -g0 along z_0 unless a family says otherwise).
G0 = sp.Symbol("g0", positive=True)


@lru_cache(maxsize=4096)
def short_primitive(expr: sp.Expr) -> sp.Expr:
    """``ui.latex.pretty`` of a primitive expression, cached (``short_form`` shares it across multiples)."""
    from helpers.ui.latex import pretty

    return pretty(expr)


def short_form(expr: sp.Expr) -> sp.Expr:
    """A short display form of a parameter-free trigonometric polynomial (``ui.latex.pretty``), cached
    on its primitive part (2 cos q3 and cos q3 share the work)."""
    content, primitive = sp.sympify(expr).as_content_primitive()
    return content * short_primitive(primitive)


def monomials(expr, q) -> dict:
    """{monomial in everything but q: [its q-dependent parts]} for an expression (expanded)."""
    groups: dict = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        independent, dependent = term.as_independent(*q, as_Add=False)
        number, monomial = independent.as_coeff_Mul()
        groups.setdefault(monomial, []).append(number * dependent)
    return groups


def display_form(expr, q) -> sp.Expr:
    """The same expression grouped by its monomials in everything but q (parameters, qd, rho), the
    factor that depends on q shortened by ``_short``: -a3 (c2 c3 - s2 s3) qd1 becomes -a3 c23 qd1."""
    ordered = sorted(monomials(expr, q).items(), key=lambda kv: sp.default_sort_key(kv[0]))
    return sp.Add(*(monomial * short_form(sp.Add(*parts)) for monomial, parts in ordered))


#: Where the centre of mass of a link lies on its axis (``serial_chain``'s ^ir_ci, in words).
COM_ON_AXIS = ("at distance $d_{ci}$ from a point of it: for a link along $z_{i-1}$, from $O_{i-1}$ towards $O_i$ "
               "for a revolute joint with $d_i \\neq 0$, else behind $O_i$; for a link along $x_i$, from the foot "
               "$O_i - a_i\\boldsymbol x_i$ of the common normal")
ASSUMPTIONS = {
    "cylinder": ("each link is a body of revolution about its axis ($x_i$ when $a_i \\neq 0$, otherwise $z_{i-1}$): its "
                 f"centre of mass $c_i$ lies on that axis, {COM_ON_AXIS}, and its principal axes of inertia are along "
                 "frame $i$, two of the moments being equal"),
    "principal": ("the centre of mass $c_i$ of each link lies on the link's axis ($x_i$ when $a_i \\neq 0$, otherwise "
                  f"$z_{{i-1}}$), {COM_ON_AXIS}, and the principal axes of inertia are along frame $i$"),
    "generic": "the links are generic rigid bodies: the centre of mass and the inertia tensor are arbitrary",
}


def latex_in(expr, q) -> str:
    from helpers.ui.latex import latex

    return latex(expr, q)


def inertia_latex(I: sp.Matrix, q) -> str:
    if I.is_diagonal():
        return r"\mathrm{diag}\left(" + ", ".join(latex_in(I[k, k], q) for k in range(3)) + r"\right)"
    return latex_in(I, q)


def dh_markdown(R: Robot) -> str:
    q = R.table.q
    lines = [r"| $i$ | joint | $\alpha_i$ | $a_i$ | $d_i$ | $\theta_i$ |", "|:-:|:-:|:-:|:-:|:-:|:-:|"]
    for i, row in enumerate(R.table.rows, start=1):
        # a constant theta_i (pi/2 of a prismatic joint) printed as alpha_i is, "\pi / 2"
        theta = latex_in(row.theta, q) if row.theta.free_symbols else sp.latex(row.theta, fold_short_frac=True)
        lines.append(f"| {i} | {'revolute' if row.joint == 'R' else 'prismatic'} | ${sp.latex(row.alpha, fold_short_frac=True)}$ | "
                     f"${latex_in(row.a, q)}$ | ${latex_in(row.d, q)}$ | ${theta}$ |")
    return "\n".join(lines)
