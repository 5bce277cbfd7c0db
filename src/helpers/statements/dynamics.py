"""The words of family ex1 (the dynamic model of a serial robot by moving frames, ``helpers.exercises.dynamics``):
its title, statement, worked solution and figure (the arm with its DH frames).

``params`` is the family's draw (the joints, the inertia assumption, whether c and g are asked), ``sol``
its solution (the robot, q and qd, the moving-frames steps, M in the dynamic coefficients rho, the minimal
parametrization, c and g when asked, and the links whose T_i is asked); the formulas are those of
``robots.moving_frames``, ``robots.parametrization`` and ``robots.lagrange``, the robot's words those of
``statements.serial_robot``.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from helpers.robots.serial_chain import Robot, robot
from helpers.statements.serial_robot import ASSUMPTIONS, dh_markdown, display_form, inertia_latex, latex_in
from helpers.statements.wording import verified_list


def title(params, sol) -> str:
    """What tells this variant apart: the joints (RPR, 4R), the inertia assumption and what is asked beyond M."""
    kinds = f"{params.n}R" if params.kinds == "R" * params.n else params.kinds
    extra = [name for name, asked in (("c", sol.c_rho is not None), ("g", params.gravity)) if asked]
    inertia = {"cylinder": "cylindrical links", "principal": "principal inertias", "generic": "generic inertias"}[params.inertia]
    asked = f"; with {' and '.join(extra)}" if extra else ""
    return f"Dynamics of {'an' if kinds[0] == 'R' else 'a'} {kinds} robot by moving frames ({inertia}{asked})"


def figure_alt(params, sol=None) -> str:
    """What the figure shows, for its alt text and caption."""
    values, q = figure_values(params)
    R = robot(params)
    lengths = ", ".join(f"{s.name} = {v:g} m" for s, v in zip(R.lengths, values))
    q_text = ", ".join(f"{x:g} {'rad' if j.kind == 'R' else 'm'}" for x, j in zip(q, params.joints))
    column = " on a grey base column" if figure_column(params) else ""
    return (f"The {params.kinds} robot in 3-D at q = ({q_text})" + (f" with {lengths}" if lengths else "")
            + f"{column}: its links from the base O_0 to O_{params.n} as thick blue segments, the joints as circles, "
            f"and each DH frame i at its origin O_i with the axes x_i (red) and z_i (blue) labelled x_0, z_0 to "
            f"x_{params.n}, z_{params.n}, and y_i as a thin green segment.")


def figure_column(params) -> float:
    """The height of the base column drawn under O_0 when link 1 lies on the axis of joint 1 (0: none)."""
    first = params.joints[0]
    return 0.3 if (first.kind == "R" and not first.a and not first.d) else 0.0


def figure_values(params) -> tuple[list[float], np.ndarray]:
    """Lengths for the drawing (0.5 m for a_i, 0.3 m for d_i) and a configuration to show."""
    R = robot(params)
    values = [0.5 if s.name.startswith("a") else 0.3 for s in R.lengths]
    q = np.array([0.5 if j.kind == "R" else 0.3 for j in params.joints])
    return values, q


#: The axis length of the frames in the figure [m], beside links of 0.5 m (a_i) and 0.3 m (d_i).
FIGURE_AXIS = 0.16


def draw_figure(fig, params, sol=None) -> None:
    """The arm with its DH frames (``ui.arm3d``), at a configuration that shows every joint."""
    from helpers.ui.arm3d import draw_dh_arm, frames_function

    R = robot(params)
    values, q = figure_values(params)
    frames = frames_function(R.table, R.lengths)(q, values)
    ax = fig.add_subplot(projection="3d")
    ax.view_init(elev=22, azim=-55)
    draw_dh_arm(ax, frames, axis_length=FIGURE_AXIS, column=figure_column(params), fit="tight")


def long_sum_latex(lhs: str, expr, q) -> str:
    from helpers.ui.latex import long_sum_latex

    return long_sum_latex(lhs, expr, q)


def _vectors(named, q) -> str:
    """``lhs = v`` for each (lhs, v), comma-separated, inline where it fits the text column, else displayed as a
    column within the list item (``helpers.ui.latex.vector_latex``); a displayed one ends the text with a
    blank line."""
    from helpers.ui.latex import vector_latex

    text = ""
    for lhs, v in named:
        tex, inline = vector_latex(lhs, v, q)
        if inline:
            text += (", " if text and not text.endswith("\n\n  ") else "") + f"${tex}$"
        else:
            text += ("" if text.endswith("\n\n  ") else "\n\n  ") + f"$$ {tex} $$\n\n  "
    return text


def _asked_T_text(sol, n: int) -> str:
    vectors = f"the three components of ${{}}^{{{n}}}\\boldsymbol\\omega_{{{n}}}$ and ${{}}^{{{n}}}\\boldsymbol v_{{c{n}}}$"
    if not sol.asked_T:
        return f" Give {vectors}."
    names = ", ".join(f"$T_{{{i}}}$" for i in sol.asked_T)
    return f" Give {names} and {vectors}."


def _lengths_belong(R: Robot, q) -> str:
    """'the DH lengths $a_{1}$, $d_{2}$ belong' (or 'length ... belongs', or none): they are part of rho."""
    names = ", ".join(f"${latex_in(x, q)}$" for x in R.lengths)
    if not R.lengths:
        return r"the DH lengths $a_i$, $d_i$ (none here) would belong"
    return f"the DH length {names} belongs" if len(R.lengths) == 1 else f"the DH lengths {names} belong"


def statement(params, sol) -> str:
    R, q, n = sol.robot, sol.q, params.n
    links = "\n".join(
        rf"- link {i}: mass $m_{{{i}}}$, ${{}}^{{{i}}}\boldsymbol r_{{c{i}}} = {latex_in(L.r_c, q)}$, "
        rf"${{}}^{{{i}}}\boldsymbol I_{{c{i}}} = {inertia_latex(L.I_c, q)}$"
        for i, L in enumerate(R.links, start=1))
    gravity = (r"Gravity acts along $-\boldsymbol z_0$: $\boldsymbol g_0 = (0, 0, -g_0)^T$ in frame 0."
               if params.gravity else "")
    items = [f"Compute ${{}}^i\\boldsymbol\\omega_i$, ${{}}^i\\boldsymbol v_i$, ${{}}^i\\boldsymbol v_{{ci}}$ and the kinetic "
             f"energy $T_i$ of every link with the moving-frames method.{_asked_T_text(sol, n)}",
             r"Give the inertia matrix $\boldsymbol M(\boldsymbol q)$ (its entries $M_{ik}$, $i \le k$).",
             r"Find a minimal linear parametrization $\boldsymbol M(\boldsymbol q)\ddot{\boldsymbol q} = "
             r"\boldsymbol Y(\boldsymbol q, \ddot{\boldsymbol q})\,\boldsymbol\rho$, in which the regressor "
             r"$\boldsymbol Y$ depends on $\boldsymbol q$ and $\ddot{\boldsymbol q}$ only: "
             + _lengths_belong(R, q)
             + r" to $\boldsymbol\rho$ like the masses and the other link parameters. How many dynamic "
             r"coefficients does $\boldsymbol\rho$ have? (The choice of $\boldsymbol\rho$ is not unique: give their "
             r"number; $\boldsymbol M$ is checked entry by entry.)"]
    if sol.c_rho is not None:
        items.append(r"Give $\boldsymbol c(\boldsymbol q, \dot{\boldsymbol q})$ from the Christoffel symbols of $\boldsymbol M$.")
    if params.gravity:
        items.append(r"Give the gravity term $\boldsymbol g(\boldsymbol q)$.")
    asked = "\n".join(f"{k}. {item}" for k, item in enumerate(items, start=1))
    return (f"The {n}-joint robot ({params.kinds}) has the Denavit-Hartenberg table (standard convention, "
            f"joint variables $q_i$):\n\n{dh_markdown(R)}\n\n"
            f"Inertial data, in frame $i$: {ASSUMPTIONS[params.inertia]}.\n\n{links}\n\n{gravity}\n\n"
            f"Asked (formulas in the named symbols; a number to 4 significant digits):\n\n{asked}\n")


def solution_text(params, sol, checks=()) -> str:
    q, n = sol.q, params.n
    out = ["**Moving frames.** With ${}^0\\boldsymbol\\omega_0 = {}^0\\boldsymbol v_0 = \\boldsymbol 0$ and, for link $i$ "
           "($\\sigma_i = 1$ for a prismatic joint),\n\n"
           "$$ {}^i\\boldsymbol\\omega_i = {}^{i-1}R_i^T\\left({}^{i-1}\\boldsymbol\\omega_{i-1} + (1-\\sigma_i)\\dot q_i\\boldsymbol z\\right),\\quad "
           "{}^i\\boldsymbol v_i = {}^{i-1}R_i^T\\left({}^{i-1}\\boldsymbol v_{i-1} + \\sigma_i\\dot q_i\\boldsymbol z\\right) + "
           "{}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol r_{i-1,i} $$\n\n"
           "$$ {}^i\\boldsymbol v_{ci} = {}^i\\boldsymbol v_i + {}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol r_{ci},\\qquad "
           "T_i = \\tfrac12 m_i\\,\\|{}^i\\boldsymbol v_{ci}\\|^2 + \\tfrac12\\,{}^i\\boldsymbol\\omega_i^T\\,{}^i\\boldsymbol I_{ci}\\,{}^i\\boldsymbol\\omega_i $$\n"]
    for i, step in enumerate(sol.steps, start=1):
        vec = {k: sp.Matrix([display_form(e, q) for e in v]) for k, v in (("w", step.omega), ("v", step.v), ("vc", step.v_c))}
        line = f"- link {i}: " + _vectors(((f"{{}}^{{{i}}}\\boldsymbol\\omega_{{{i}}}", vec["w"]),
                                           (f"{{}}^{{{i}}}\\boldsymbol v_{{{i}}}", vec["v"]),
                                           (f"{{}}^{{{i}}}\\boldsymbol v_{{c{i}}}", vec["vc"])), q)
        after = "" if line.endswith("\n\n  ") else ",\n\n  "  # a displayed vector already ends the paragraph
        if i in sol.asked_T:
            line += f"{after}$$ {long_sum_latex(f'T_{{{i}}}', display_form(step.T, q), q)} $$"
        else:
            line += ("" if after else " ") + f"($T_{{{i}}}$ from the formula above: too long to write out here)"
        out.append(line)
    rho_defs = "\n".join(f"- $\\rho_{{{l + 1}}} = {latex_in(value, q)}$" for l, value in enumerate(sol.par.rho))
    entries = "\n".join(f"$$ {long_sum_latex(f'M_{{{i + 1}{k + 1}}}', sol.M_rho[i, k], q)} $$"
                        for i in range(n) for k in range(i, n))
    out.append(f"\n**Inertia matrix.** $\\boldsymbol M(\\boldsymbol q)$ is the Hessian of $T = \\sum_i T_i$ in "
               f"$\\dot{{\\boldsymbol q}}$. Written with the dynamic coefficients below (symmetric, $M_{{ki}} = M_{{ik}}$):\n\n{entries}\n")
    Y = sp.zeros(n, sol.par.n_coefficients)
    for l, r in enumerate(sol.rho):
        for i in range(n):
            Y[i, l] = sp.Add(*(sol.M_rho[i, k].coeff(r) * sol.par.qdd[k] for k in range(n)))
    Y_entries = ", ".join(f"$Y_{{{i + 1},{l + 1}}} = {latex_in(Y[i, l], q)}$" for i in range(n)
                          for l in range(sol.par.n_coefficients) if Y[i, l] != 0)
    out.append(f"**Minimal parametrization.** $\\boldsymbol M(\\boldsymbol q)\\ddot{{\\boldsymbol q}} = "
               f"\\boldsymbol Y(\\boldsymbol q, \\ddot{{\\boldsymbol q}})\\boldsymbol\\rho$ with "
               f"**{sol.par.n_coefficients} coefficients** (one choice among many bases):\n\n{rho_defs}\n\n"
               f"and the nonzero entries of $\\boldsymbol Y$: {Y_entries}.\n")
    if sol.c_rho is not None:
        cs = "\n".join(f"$$ {long_sum_latex(f'c_{{{i + 1}}}', display_form(sol.c_rho[i], q), q)} $$" for i in range(n))
        out.append("**Coriolis and centrifugal terms.** $c_i = \\dot{\\boldsymbol q}^T C_i(\\boldsymbol q)\\dot{\\boldsymbol q}$, "
                   "$C_i = \\tfrac12\\left(\\partial M_i/\\partial\\boldsymbol q + (\\partial M_i/\\partial\\boldsymbol q)^T - "
                   "\\partial M/\\partial q_i\\right)$ ($M_i$ the $i$-th column of $M$):\n\n" + cs + "\n")
    if sol.g is not None:
        gs = "\n".join(f"$$ {long_sum_latex(f'g_{{{i + 1}}}', display_form(sol.g[i], q), q)} $$" for i in range(n))
        out.append("**Gravity.** $U = -\\sum_i m_i\\,\\boldsymbol g_0^T\\boldsymbol p_{ci}(\\boldsymbol q)$ and "
                   "$\\boldsymbol g(\\boldsymbol q) = (\\partial U/\\partial\\boldsymbol q)^T$:\n\n" + gs + "\n")
    if checks:
        out.append(verified_list(checks))
    return "\n".join(out)
