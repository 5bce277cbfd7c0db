"""The words of family ex10 (adaptive trajectory tracking, Slotine-Li, ``helpers.exercises.adaptive``):
its title, statement, worked solution and figure, and how its robots, joints and units are named.

``params`` is the family's draw (the kind of robot, its physical parameters, the instant, the gains and
the run's reference), ``sol`` its solution (the library's step at the instant, a and Y as numbers and
expressions, Vdot and the excitation of the reference); the formulas are those of ``control.adaptive``.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from helpers.control import adaptive as ad
from helpers.statements.wording import matrix, num, row, verified_list
from helpers.ui.latex import LINE_WIDTH, tex_width

KIND_NAMES = {"pendulum": "a pendulum", "pendulum_friction": "a pendulum with viscous friction",
              "2R_horizontal": "a planar 2R arm in a horizontal plane", "2R_vertical": "a planar 2R arm in a vertical plane",
              "PR": "the PR robot"}


def is_pendulum(kind: str) -> bool:
    """The pendulum kinds (with or without friction): their a is asked in words, their Y as expressions."""
    return kind.startswith("pendulum")


def joint_units(kind: str) -> tuple[str, ...]:
    """The unit of each joint variable: the PR's slider in m, every other joint in rad."""
    return ("m", "rad") if kind == "PR" else ("rad",) * (1 if is_pendulum(kind) else 2)


def g_row(v) -> str:
    """A tuple of the statement's short decimals, each as typed (no padding, no rounding)."""
    return "(" + ",\\ ".join(f"{float(x):g}" for x in np.ravel(v)) + ")"


def wide_matrix(lhs: str, name: str, A) -> str:
    """``lhs = A`` in the statement's symbols (``tex``) when it fits the text column, else its entries one
    under the other (``name_{ik} = ...``, each broken between whole terms): what ``ui.latex.entries_latex``
    does, with this family's names of the symbols."""
    whole = f"{lhs} = {tex(A)}"
    if tex_width(whole) <= LINE_WIDTH:
        return whole
    A = sp.Matrix(A)
    rows = []
    for i in range(A.shape[0]):
        for k in range(A.shape[1]):
            lines, line = [], ""
            for term in sp.Add.make_args(sp.expand(A[i, k])):   # an entry wider than the column: a line per few terms
                piece = tex(term)
                piece = piece if piece.startswith("-") or not line else "+ " + piece
                if line and tex_width(f"{name}_{{11}} = {line} {piece}") > LINE_WIDTH:
                    lines.append(line)
                    line = r"\quad " + piece
                else:
                    line = f"{line} {piece}".strip()
            lines.append(line)
            rows.append(rf"{name}_{{{i + 1}{k + 1}}} &= " + r" \\ &".join(lines))
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


def tex(expr) -> str:
    """LaTeX with the joint symbols as q_1, \\dot q_1, \\dot q_{r1}, \\ddot q_{r1}."""
    names = {}
    for sym in sp.sympify(expr).free_symbols:
        name = sym.name
        for prefix, out in (("qdd_r", r"\ddot q_{r%s}"), ("qd_r", r"\dot q_{r%s}"), ("qd", r"\dot q_{%s}"),
                            ("q", "q_{%s}")):
            if name.startswith(prefix) and name[len(prefix):].isdigit():
                names[sym] = out % name[len(prefix):]
                break
    return sp.latex(expr, symbol_names=names)


def unit_text(units) -> str:
    """One unit for equal units, else the tuple of them: ``rad``, ``(m, rad)``."""
    units = tuple(units)
    return units[0] if len(set(units)) == 1 else "(" + ", ".join(units) + ")"


def a_formulas(kind: str) -> str:
    """a_1 = ..., a_2 = ... in LaTeX, from the library's expressions."""
    return ",\\quad ".join(f"a_{l + 1} = {sp.latex(x)}" for l, x in enumerate(ad.model(kind).a))


def values_text(params) -> str:
    units = {"m": "kg", "m1": "kg", "m2": "kg", "d": "m", "d1": "m", "d2": "m", "d_c2": "m", "l1": "m", "I": "kg m$^2$",
             "I_1z": "kg m$^2$", "I_2z": "kg m$^2$", "I_c2": "kg m$^2$", "g0": "m/s$^2$", "F_v": "N m s/rad"}
    symbols = dict(zip(ad.model(params.kind).names, ad.model(params.kind).params))
    return ", ".join(f"${sp.latex(symbols[k])} = {x:g}$ {units[k]}" for k, x in params.values)


def reference_text(params, tex: bool = True) -> str:
    if params.set_point:
        return (f"the set point $\\boldsymbol q_d = {g_row(params.offset)}$" if tex
                else f"the set point q_d = {tuple(params.offset)}")
    terms = []
    for i in range(params.n):
        parts = [f"{params.offset[i]:g}"] + [f"{A:+g}\\sin({w:g}t)" for A, w in zip(params.amplitudes[i], params.omegas)]
        terms.append(f"q_{{d,{i + 1}}}(t) = " + " ".join(parts))
    if not tex:
        return "the sum of sinusoids " + "; ".join(terms).replace("\\sin", "sin").replace("{", "").replace("}", "")
    return "the sum of sinusoids $" + ",\\quad ".join(terms) + "$"


def title(params, sol=None) -> str:
    ref = "a set point" if params.set_point else f"{len(params.omegas)} sinusoids"
    return f"Adaptive control of {KIND_NAMES[params.kind]}: regressor, law, Lyapunov and excitation along {ref}"


def robot_text(params) -> str:
    kind = params.kind
    if is_pendulum(kind):
        text = ("A pendulum (one revolute joint with a horizontal axis) moves in a vertical plane. Its link has mass $m$, its "
                "centre of mass at the distance $d$ from the joint axis, and the inertia $I$ about the axis through the centre "
                "of mass parallel to the joint axis; $q$ is the angle of the link from the **downward** vertical, and gravity "
                "is $g_0$.")
        if kind == "pendulum_friction":
            text += " The joint has viscous friction: the friction torque $-F_v\\dot q$ acts on the link."
        return text + f" The data: {values_text(params)}."
    if kind.startswith("2R"):
        where = ("in a vertical plane, gravity $g_0$ along $-\\boldsymbol y_0$" if kind == "2R_vertical"
                 else "in a horizontal plane (no gravity acts)")
        g = (r"\boldsymbol g = \begin{pmatrix} a_4\cos q_1 + a_5\cos(q_1 + q_2) \\ a_5\cos(q_1 + q_2) \end{pmatrix}"
             if kind == "2R_vertical" else r"\boldsymbol g = \boldsymbol 0")
        return ("A planar 2R arm moves " + where + " (D-H angles: $q_1$ of link 1 from $\\boldsymbol x_0$, $q_2$ of link 2 "
                "relative to link 1). Link $i$ has mass $m_i$, its centre of mass on the link's axis at $d_i$ from joint $i$, "
                "and the inertia $I_{iz}$ about the centre of mass, normal to the plane; link 1 has length $l_1$. Its model "
                "$\\boldsymbol M(\\boldsymbol q)\\ddot{\\boldsymbol q} + \\boldsymbol C(\\boldsymbol q, \\dot{\\boldsymbol q})"
                "\\dot{\\boldsymbol q} + \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau$ has\n\n"
                r"$$ \boldsymbol M = \begin{pmatrix} a_1 + 2a_2\cos q_2 & a_3 + a_2\cos q_2 \\ a_3 + a_2\cos q_2 & a_3 "
                r"\end{pmatrix},\quad " + g + " $$\n\n"
                f"with $\\boldsymbol a = (a_1, \\dots, a_{params.p})$: $${a_formulas(kind)}.$$ The data: {values_text(params)}.")
    return ("The PR robot moves in a vertical plane $(\\boldsymbol x_0, \\boldsymbol z_0)$ with $\\boldsymbol z_0$ pointing "
            "**down**, along gravity $g_0$: joint 1 (prismatic) slides along $\\boldsymbol z_0$ by $q_1$ [m], carrying "
            "the slider of mass $m_1$; joint 2 (revolute, axis horizontal) turns link 2 by $q_2$ measured from "
            "$\\boldsymbol x_0$, its centre of mass at $(d_{c2}\\cos q_2,\\ q_1 - d_{c2}\\sin q_2)$, mass $m_2$ and inertia "
            "$I_{c2}$ about it. Its model $\\boldsymbol M(\\boldsymbol q)\\ddot{\\boldsymbol q} + \\boldsymbol C(\\boldsymbol q, "
            "\\dot{\\boldsymbol q})\\dot{\\boldsymbol q} + \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau$ has\n\n"
            r"$$ \boldsymbol M = \begin{pmatrix} a_1 & -a_2\cos q_2 \\ -a_2\cos q_2 & a_3 \end{pmatrix},\quad "
            r"\boldsymbol g = \begin{pmatrix} -a_4 \\ a_5\cos q_2 \end{pmatrix} $$" "\n\n"
            f"with $$ {a_formulas(kind)}. $$ The data: {values_text(params)}.")


def statement(params, sol) -> str:
    kind, n, p = params.kind, params.n, params.p
    ju = joint_units(kind)
    vel = unit_text(u + "/s" for u in ju)
    law = ("$$ \\tau = Y(q, \\dot q, \\dot q_r, \\ddot q_r)\\,\\hat{\\boldsymbol a} + K_D s $$" if n == 1 else
           "$$ \\boldsymbol\\tau = \\boldsymbol Y(\\boldsymbol q, \\dot{\\boldsymbol q}, \\dot{\\boldsymbol q}_r, "
           "\\ddot{\\boldsymbol q}_r)\\,\\hat{\\boldsymbol a} + \\boldsymbol K_D\\boldsymbol s $$")
    lhs = ("M\\ddot q_r + g(q)" + (" + F_v\\dot q_r" if kind == "pendulum_friction" else "") if n == 1 else
           "\\boldsymbol M(\\boldsymbol q)\\ddot{\\boldsymbol q}_r + \\boldsymbol C(\\boldsymbol q, \\dot{\\boldsymbol q})"
           "\\dot{\\boldsymbol q}_r + \\boldsymbol g(\\boldsymbol q)")
    lines = [robot_text(params), "",
             "It tracks a desired motion $\\boldsymbol q_d(t)$ under the **Slotine–Li adaptive controller**. With the error "
             "$\\boldsymbol e = \\boldsymbol q_d - \\boldsymbol q$ (this sign), the reference velocity and acceleration "
             "$\\dot{\\boldsymbol q}_r = \\dot{\\boldsymbol q}_d + \\boldsymbol\\Lambda\\boldsymbol e$, "
             "$\\ddot{\\boldsymbol q}_r = \\ddot{\\boldsymbol q}_d + \\boldsymbol\\Lambda\\dot{\\boldsymbol e}$ and "
             "$\\boldsymbol s = \\dot{\\boldsymbol q}_r - \\dot{\\boldsymbol q} = \\dot{\\boldsymbol e} + \\boldsymbol\\Lambda\\boldsymbol e$, "
             f"the regressor $\\boldsymbol Y$ ({n} x {p}) is defined by ${lhs} = \\boldsymbol Y\\boldsymbol a$"
             + ("" if n == 1 else " ($\\boldsymbol C$ from the Christoffel symbols of $\\boldsymbol M$)")
             + "; its entries hold no physical parameter. The law is", "", law, "",
             "and the update law of the estimates $\\hat{\\boldsymbol a}$ is the one that makes "
             "$V = \\tfrac12\\boldsymbol s^T\\boldsymbol M\\boldsymbol s + \\tfrac12\\tilde{\\boldsymbol a}^T\\boldsymbol\\Gamma^{-1}"
             "\\tilde{\\boldsymbol a}$ ($\\tilde{\\boldsymbol a} = \\hat{\\boldsymbol a} - \\boldsymbol a$, $\\boldsymbol a$ constant) "
             "non-increasing along the closed loop for every $\\tilde{\\boldsymbol a}$.", "",
             f"The gains: $\\boldsymbol\\Lambda = \\mathrm{{diag}}{g_row(params.Lambda)}$ 1/s, "
             f"$\\boldsymbol K_D = \\mathrm{{diag}}{g_row(params.K_D)}$, $\\boldsymbol\\Gamma = \\mathrm{{diag}}{g_row(params.Gamma)}$ "
             "(SI units). At one instant the robot is at "
             f"$\\boldsymbol q = {g_row(params.q)}$ with $\\dot{{\\boldsymbol q}} = {g_row(params.qd)}$, the desired motion "
             f"is at $\\boldsymbol q_d = {g_row(params.q_d)}$, $\\dot{{\\boldsymbol q}}_d = {g_row(params.qd_d)}$, "
             f"$\\ddot{{\\boldsymbol q}}_d = {g_row(params.qdd_d)}$ (units {', '.join(ju)} and their rates), and the "
             f"estimates are $\\hat{{\\boldsymbol a}} = {g_row(params.a_hat)}$.", "",
             "Asked (SI units; **give 4 significant digits**):", ""]
    if is_pendulum(kind):
        names = ", ".join(f"`{s}`" for s in ad.PARAMETERS[kind])
        lines += ["1. $\\boldsymbol a$ in terms of the physical parameters (type " + names + "): $a_1$ is the inertia about "
                  "the joint axis, $a_2$ the amplitude of the gravity torque (its largest value over $q$)"
                  + (", $a_3$ the viscous friction coefficient" if kind == "pendulum_friction" else "") + ";",
                  "2. the entries of $Y(q, \\dot q, \\dot q_r, \\ddot q_r)$ (the row $Y_{11}, Y_{12}, \\dots$ that matches "
                  "$a_1, a_2, \\dots$), as expressions in `q1`, `qd1`, `qd_r1`, `qdd_r1` ($q$, $\\dot q$, $\\dot q_r$, "
                  "$\\ddot q_r$);"]
    else:
        lines += ["1. the numbers of $\\boldsymbol a$ (in the order stated);",
                  "2. the numbers of $\\boldsymbol Y(\\boldsymbol q, \\dot{\\boldsymbol q}, \\dot{\\boldsymbol q}_r, "
                  f"\\ddot{{\\boldsymbol q}}_r)$ at the instant ({n} x {p}, row by row);"]
    lines += [f"3. at the instant: $\\dot{{\\boldsymbol q}}_r$ and $\\boldsymbol s$ [{vel}], the torque $\\boldsymbol\\tau$ of the "
              "law, and $\\dot{\\hat{\\boldsymbol a}}$ of the update law;",
              "4. $\\dot V$ along the closed loop, as an expression in the entries of $\\boldsymbol s$ and "
              "$\\boldsymbol K_D = \\mathrm{diag}(K_{D1}, \\dots)$ (type `s1`, `K_D1`, ..."
              + (", and `F_v`" if kind == "pendulum_friction" else "") + "), for any instant;",
              "5. the value of $\\dot V$ [W] at the instant;",
              f"6. a run starts at rest at $\\boldsymbol q(0) = {g_row(np.round(params.q0, 6))}$ with the estimates and gains above and "
              f"the reference {reference_text(params)} (t in s). The excitation matrix "
              "$\\boldsymbol W = \\int_0^{T}\\boldsymbol Y_d^T\\boldsymbol Y_d\\,dt$ with "
              "$\\boldsymbol Y_d = \\boldsymbol Y(\\boldsymbol q_d, \\dot{\\boldsymbol q}_d, \\dot{\\boldsymbol q}_d, "
              f"\\ddot{{\\boldsymbol q}}_d)$ over $T = {params.t_final:g}$ s: give its rank (an integer from 0 to {p}); "
              "does $\\hat{\\boldsymbol a}$ converge to $\\boldsymbol a$ along this reference?"]
    return "\n".join(lines) + "\n"


def solution_text(params, sol, checks=()) -> str:
    kind, p = params.kind, params.p
    st = sol.step
    mo = ad.model(kind)
    lines = []
    if is_pendulum(kind):
        lines += ["**1-2.** The kinetic energy $\\tfrac12(I + md^2)\\dot q^2$ (parallel axes) and the potential energy "
                  "$-mg_0d\\cos q$ give $M = I + md^2$, $g(q) = mg_0d\\sin q$ and $C = 0$ (one joint), so",
                  "", f"$$ \\boldsymbol a^T = {tex(sp.Matrix(mo.a).T)},\\qquad Y = {tex(mo.Y)}. $$", ""]
    else:
        lines += [f"**1.** $\\boldsymbol a = {row(sol.a, 4)}$.", "",
                  "**2.** $\\boldsymbol C$ from the Christoffel symbols $c_{ijk} = \\tfrac12(\\partial_k M_{ij} + \\partial_j M_{ik} "
                  "- \\partial_i M_{jk})$, and $\\boldsymbol Y$ collects the coefficients of each $a_l$ in "
                  "$\\boldsymbol M\\ddot{\\boldsymbol q}_r + \\boldsymbol C\\dot{\\boldsymbol q}_r + \\boldsymbol g$:", "",
                  "$$ " + wide_matrix(r"\boldsymbol Y", "Y", mo.Y) + ", $$", "",
                  f"at the instant (with $\\dot{{\\boldsymbol q}}_r$, $\\ddot{{\\boldsymbol q}}_r$ of 3.) "
                  f"$$ \\boldsymbol Y = {matrix(st.Y)}. $$", ""]
    lines += [f"**3.** $\\boldsymbol e = {row(st.e)}$, $\\dot{{\\boldsymbol e}} = {row(st.ed)}$, "
              f"$\\dot{{\\boldsymbol q}}_r = \\dot{{\\boldsymbol q}}_d + \\boldsymbol\\Lambda\\boldsymbol e = {row(st.qd_r)}$, "
              f"$\\ddot{{\\boldsymbol q}}_r = {row(st.qdd_r)}$, $\\boldsymbol s = {row(st.s)}$; "
              f"$\\boldsymbol\\tau = \\boldsymbol Y\\hat{{\\boldsymbol a}} + \\boldsymbol K_D\\boldsymbol s = {row(st.tau)}$ and "
              f"$\\dot{{\\hat{{\\boldsymbol a}}}} = \\boldsymbol\\Gamma\\boldsymbol Y^T\\boldsymbol s = {row(st.a_hat_dot)}$.", "",
              "**4.** Along the closed loop, by the model and $\\dot{\\boldsymbol q} = \\dot{\\boldsymbol q}_r - \\boldsymbol s$: "
              "$\\boldsymbol M\\dot{\\boldsymbol s} = \\boldsymbol Y\\boldsymbol a - \\boldsymbol C\\boldsymbol s - \\boldsymbol\\tau"
              + (" - F_v s" if kind == "pendulum_friction" else "")
              + " = -\\boldsymbol Y\\tilde{\\boldsymbol a} - \\boldsymbol K_D\\boldsymbol s - \\boldsymbol C\\boldsymbol s"
              + (" - F_v s" if kind == "pendulum_friction" else "") + "$; then "
              "$\\dot V = \\boldsymbol s^T\\boldsymbol M\\dot{\\boldsymbol s} + \\tfrac12\\boldsymbol s^T\\dot{\\boldsymbol M}\\boldsymbol s "
              "+ \\tilde{\\boldsymbol a}^T\\boldsymbol\\Gamma^{-1}\\dot{\\hat{\\boldsymbol a}} = -\\boldsymbol s^T\\boldsymbol Y\\tilde{\\boldsymbol a} "
              "+ \\tilde{\\boldsymbol a}^T\\boldsymbol\\Gamma^{-1}\\dot{\\hat{\\boldsymbol a}} - \\boldsymbol s^T\\boldsymbol K_D\\boldsymbol s"
              " + \\tfrac12\\boldsymbol s^T(\\dot{\\boldsymbol M} - 2\\boldsymbol C)\\boldsymbol s"
              + (" - F_v s^2" if kind == "pendulum_friction" else "") + "$. The skew-symmetric term vanishes, and the cross "
              "terms cancel for every $\\tilde{\\boldsymbol a}$ only with $\\dot{\\hat{\\boldsymbol a}} = \\boldsymbol\\Gamma\\boldsymbol Y^T"
              f"\\boldsymbol s$: $$ \\dot V = {tex(sol.V_dot_expr)} \\le 0. $$", "",
              f"**5.** $\\dot V = {num(sol.V_dot)}$ W.", ""]
    ex = sol.excitation
    if params.set_point:
        why = ("At a set point $\\dot{\\boldsymbol q}_d = \\ddot{\\boldsymbol q}_d = \\boldsymbol 0$, so $\\boldsymbol Y_d$ is the "
               "constant $\\boldsymbol Y(\\boldsymbol q_d, \\boldsymbol 0, \\boldsymbol 0, \\boldsymbol 0)$: only the gravity columns "
               f"survive, $\\boldsymbol W = T\\boldsymbol Y_d^T\\boldsymbol Y_d$ has rank {ex.rank} < {p}, and "
               "$\\hat{\\boldsymbol a}$ does **not** converge to $\\boldsymbol a$ in general: it stops where "
               "$\\boldsymbol Y_d(\\hat{\\boldsymbol a} - \\boldsymbol a) = \\boldsymbol 0$ (the gravity torque at $\\boldsymbol q_d$ is "
               "learned, not $\\boldsymbol a$), while $\\boldsymbol e \\to \\boldsymbol 0$ all the same (Barbalat).")
    else:
        why = (f"The sinusoids make the columns of $\\boldsymbol Y_d(t)$ linearly independent functions of time: $\\boldsymbol W$ "
               f"has full rank {ex.rank} ($\\lambda_{{\\min}}(\\boldsymbol W)/T = {ex.lambda_min_rate:.4g}$): the reference is "
               "persistently exciting and $\\hat{\\boldsymbol a} \\to \\boldsymbol a$ as $\\boldsymbol e \\to \\boldsymbol 0$.")
    lines += [f"**6.** rank $\\boldsymbol W$ = {ex.rank}. " + why, ""]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def figure_alt(params, sol=None) -> str:
    what = ("constant lines at the set point" if params.set_point else
            f"the sum of {len(params.omegas)} sinusoids, one curve per joint")
    return (f"The run's reference q_d(t) over 0 to {params.t_final:g} s: {what}; the start q(0) = "
            f"({', '.join(f'{float(x):g}' for x in np.round(params.q0, 6))}) marked at t = 0.")


def draw_figure(fig, params, sol=None) -> None:
    ax = fig.add_subplot()
    t = np.linspace(0.0, params.t_final, 301)
    qd = np.array([params.reference.at(tk)[0] for tk in t])
    units = joint_units(params.kind)
    for i in range(params.n):
        (line,) = ax.plot(t, qd[:, i], lw=2, label=f"$q_{{d,{i + 1}}}(t)$ [{units[i]}]")
        ax.plot([0.0], [params.q0[i]], marker="o", color=line.get_color(), ls="none",
                label=f"$q_{i + 1}(0)$")
    ax.set(xlabel="t [s]", ylabel="reference")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
