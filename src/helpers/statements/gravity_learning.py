"""The words of family ex11 (PD with gravity compensation and the iterative learning of gravity,
``helpers.exercises.gravity_learning``): its title, statement, worked solution and figure.

``params`` is the family's draw (a pendulum or a planar 2R in a vertical plane, K_P, gamma, q_d, q_0
and the dampings of the runs), ``sol`` its solution (the library's ``gravity_learning.Solution``: alpha,
the equilibria, the iterates, u_inf and rho; and q_bar); the formulas are those of
``control.gravity_learning``.
"""
from __future__ import annotations

import numpy as np

from helpers.control import gravity_learning as gl
from helpers.statements.wording import matrix, num, row, verified_list


def title(params, sol=None) -> str:
    robot = "a pendulum" if params.n == 1 else "a 2R arm"
    return (f"Learning gravity on {robot}: K_P = diag({', '.join(f'{k:g}' for k in params.K_P)}) N m/rad, "
            f"γ = {params.gamma:g}")


def figure_alt(params, sol=None) -> str:
    robot = "pendulum" if params.n == 1 else "2R arm"
    return (f"The {robot} in a vertical plane, gravity pointing down along minus y0, drawn at the set point "
            f"q_d = ({', '.join(f'{x:g}' for x in params.q_d)}) rad in blue and, faint, at the initial "
            f"configuration q_0 = ({', '.join(f'{x:g}' for x in params.q_0)}) rad, with the joint angles labelled.")


def _arm_text(params) -> str:
    if params.n == 1:
        return (f"A pendulum (one revolute joint, a link of length $l = {params.lengths[0]:g}$ m, mass "
                f"$m = {params.masses[0]:g}$ kg, centre of mass on the link at $d = {params.com[0]:g}$ m from the joint, "
                f"inertia $I = {params.inertia[0]:g}$ kg m$^2$ about it) moves in a vertical plane; $q$ is the angle of "
                "the link from the $\\boldsymbol x_0$ axis (counterclockwise positive), and gravity $g_0 = 9.81$ m/s$^2$ "
                "acts along $-\\boldsymbol y_0$ (so the link hangs down at $q = -\\pi/2$).")
    return (f"A planar 2R arm moves in a vertical plane: gravity $g_0 = 9.81$ m/s$^2$ acts along $-\\boldsymbol y_0$; "
            "$q_1$ is the angle of link 1 from the $\\boldsymbol x_0$ axis and $q_2$ that of link 2 from link 1 "
            "(counterclockwise positive; the arm hangs down at $\\boldsymbol q = (-\\pi/2, 0)$). Link $i$ has length "
            f"$l_i$, mass $m_i$, its centre of mass on the link's axis at $d_i$ from joint $i$ and inertia $I_i$ about "
            f"it: $l = {row(params.lengths, 2)}$ m, $m = {row(params.masses, 1)}$ kg, $d = {row(params.com, 2)}$ m, "
            f"$I = {row(params.inertia, 3)}$ kg m$^2$.")


def statement(params, sol=None) -> str:
    n = params.n
    S = _symbols(n)
    q, qd, u, g, KP, lam, zero, tau = (S[k] for k in ("q", "qd", "u", "g", "KP", "lam", "zero", "tau"))
    vec = (lambda v: f"{v[0]:g}") if n == 1 else (lambda v: row(v, 2))
    KD = "k_D" if n == 1 else "\\boldsymbol K_D"
    K_text = (f"k_P = {params.K_P[0]:g}" if n == 1 else
              f"\\boldsymbol K_P = \\mathrm{{diag}}({', '.join(f'{k:g}' for k in params.K_P)})")
    lines = [
        _arm_text(params) + " Its model is $\\boldsymbol M(\\boldsymbol q)\\ddot{\\boldsymbol q} + "
        "\\boldsymbol c(\\boldsymbol q, \\dot{\\boldsymbol q}) + \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau$.",
        "",
        f"A controller regulates the arm to the set point ${qd} = {vec(params.q_d)}$ rad with the position gain "
        f"${K_text}$ N m/rad and a damping ${KD} > 0$, in three ways: **PD with constant gravity compensation** "
        f"${tau} = {KP}({qd} - {q}) - {KD}\\dot{{{q}}} + {g}({qd})$; **PD alone** "
        f"${tau} = {KP}({qd} - {q}) - {KD}\\dot{{{q}}}$; and the **iterative learning of gravity**: iteration "
        f"$i = 1, 2, \\dots$ starts at rest at ${q}_{{i-1}}$ and applies ${tau} = \\gamma {KP}({qd} - {q}) - "
        f"{KD}\\dot{{{q}}} + {u}_{{i-1}}$ until the arm is at rest at ${q}_i$; then "
        f"${u}_i = \\gamma {KP}({qd} - {q}_i) + {u}_{{i-1}}$. Here $\\gamma = {params.gamma:g}$, ${u}_0 = {zero}$, "
        f"and the arm is initially at rest at ${q}_0 = {vec(params.q_0)}$ rad.",
        "",
        "Norms: $\\|\\cdot\\|$ is the Euclidean norm of a vector and the induced 2-norm (largest singular value) of a "
        "matrix. Angles are real numbers, not taken modulo $2\\pi$ (a configuration and the same one with a joint "
        "angle increased by $2\\pi$ are different equilibria of a PD law).",
        "",
        "Asked (SI units, angles in rad; give 4 significant digits):",
        "",
        f"1. the bound $\\alpha = \\max_{{{q}}} \\|\\partial {g}/\\partial {q}\\|_2$ [N m/rad];",
        f"2. the number of equilibria of PD with constant gravity compensation, i.e. of the solutions ${q}$ of "
        f"${KP}({qd} - {q}) + {g}({qd}) - {g}({q}) = {zero}$ (${qd}$ is one of them); does the sufficient condition "
        f"${lam} > \\alpha$ for ${qd}$ to be the only one hold?",
        f"3. the rest configuration ${S['qbar']}$ [rad] of PD alone (with these data it has only one);",
        f"4. the first two iterates of the learning scheme: ${q}_1$ [rad], ${u}_1$ [N m], ${q}_2$ [rad], ${u}_2$ [N m];",
        f"5. the limit ${u}_\\infty = \\lim_{{i\\to\\infty}} {u}_i$ [N m] (and the limit of ${q}_i$);",
        f"6. the contraction factor $\\rho$ of the bound $\\|{q}_i - {qd}\\| \\le \\rho\\,\\|{q}_{{i-1}} - {qd}\\|$ "
        f"($i \\ge 2$) that follows from $\\alpha$, $\\gamma$ and ${lam}$ alone (dimensionless).",
    ]
    return "\n".join(lines) + "\n"


def _symbols(n: int) -> dict:
    """The LaTeX names of the statement and the solution: scalars for a pendulum, bold vectors for a 2R."""
    if n == 1:
        return dict(q="q", qd="q_d", u="u", g="g", KP="k_P", lam="k_P", zero="0", qbar=r"\bar q", tau=r"\tau")
    return dict(q=r"\boldsymbol q", qd=r"\boldsymbol q_d", u=r"\boldsymbol u", g=r"\boldsymbol g", KP=r"\boldsymbol K_P",
                lam=r"\lambda_{\min}(\boldsymbol K_P)", zero=r"\boldsymbol 0", qbar=r"\bar{\boldsymbol q}",
                tau=r"\boldsymbol\tau")


def _value(v, digits: int = 4) -> str:
    """A value of the solution: a number for a pendulum, a row for a 2R."""
    v = np.ravel(v)
    return num(v[0], digits) if v.size == 1 else row(v, digits)


def solution_text(params, sol, checks=()) -> str:
    arm, lib, it, n = params.arm, sol.lib, sol.iterates, params.n
    S = _symbols(n)
    q, qd, u, g, KP, lam = S["q"], S["qd"], S["u"], S["g"], S["KP"], S["lam"]
    c = gl.gravity_coefficients(arm)
    lam_value, gl_min = lib.lambda_min_K_P, params.gamma * lib.lambda_min_K_P
    table = "\n".join(f"| {i} | ${_value(it.q[i])}$ | ${_value(it.u[i])}$ | {num(np.linalg.norm(it.q[i] - params.q_d), 6)} |"
                      for i in range(len(it.q)))
    eq = "; ".join(f"${_value(e.q)}$ rad ({'stable' if e.stable else 'unstable'})" for e in lib.equilibria)
    if n == 1:
        gravity = f"$$g(q) = m g_0 d\\cos q = {num(params.g0 * c[0])}\\cos q\\ \\text{{N m}}.$$"
        alpha = (f"$g'(q) = -m g_0 d\\sin q$, largest in absolute value at $q = \\pm\\pi/2$: $\\alpha = m g_0 d = "
                 f"{num(lib.alpha)}$ N m/rad.")
    else:
        B = gl.gravity_bound_matrix(arm)
        gravity = ("$$\\boldsymbol g(\\boldsymbol q) = \\begin{pmatrix} g_0 c_1\\cos q_1 + g_0 c_2\\cos(q_1 + q_2) \\\\ "
                   f"g_0 c_2\\cos(q_1 + q_2)\\end{{pmatrix}},\\quad c_1 = m_1d_1 + m_2l_1 = {num(c[0])},\\ "
                   f"c_2 = m_2d_2 = {num(c[1])}\\ \\text{{kg m}}.$$")
        alpha = ("$\\partial\\boldsymbol g/\\partial\\boldsymbol q = -g_0\\begin{pmatrix} c_1s_1 + c_2s_{12} & c_2s_{12} \\\\ "
                 "c_2s_{12} & c_2s_{12}\\end{pmatrix}$; every entry is largest in absolute value at the upright pose "
                 "$s_1 = s_{12} = 1$, and so is the 2-norm: $\\alpha = \\|\\boldsymbol B\\|_2$, the largest eigenvalue of "
                 f"$\\boldsymbol B = {matrix(B)}$, $\\alpha = g_0(c_1 + 2c_2 + \\sqrt{{c_1^2 + 4c_2^2}})/2 = {num(lib.alpha)}$ "
                 "N m/rad.")
    holds = lib.unique_equilibrium
    verdict = (f"holds: ${qd}$ is the only equilibrium (and it is globally asymptotically stable)" if holds else
               "fails, and here other equilibria exist" if sol.n_equilibria > 1 else
               f"fails, yet ${qd}$ is the only equilibrium (the condition is sufficient, not necessary)")
    lines = [
        f"**Gravity.** $U = g_0\\sum_k c_k\\sin\\sigma_k$ with $\\sigma_k = q_1 + \\dots + q_k$ and "
        f"$c_k = m_kd_k + l_k(m_{{k+1}} + \\dots + m_n)$: {gravity}",
        "",
        f"**1.** {alpha}",
        "",
        f"**2.** ${lam} = {lam_value:g} {'>' if holds else '<'} \\alpha = {num(lib.alpha)}$: the sufficient condition "
        f"{verdict}. The solutions of ${KP}({qd} - {q}) + {g}({qd}) - {g}({q}) = {S['zero']}$ all lie in the box "
        f"$|q_j - q_{{d,j}}| \\le (|g_j(q_d)| + g_0\\sum_{{k \\ge j}} c_k)/k_{{P,j}}$; a root finder from a grid of starts "
        f"covering it finds **{sol.n_equilibria}**: {eq}.",
        "",
        f"**3.** ${KP}({qd} - {S['qbar']}) = {g}({S['qbar']})$: ${S['qbar']} = {_value(sol.q_bar)}$ rad, a steady error "
        f"${qd} - {S['qbar']} = {_value(np.array(params.q_d) - sol.q_bar)}$ rad.",
        "",
        f"**4.** Each rest solves $\\gamma {KP}({qd} - {q}_i) + {u}_{{i-1}} = {g}({q}_i)$, with one solution since "
        f"$\\gamma {lam} = {gl_min:g} > \\alpha$ (so ${q}_1$ does not depend on ${q}_0$), and then "
        f"${u}_i = \\gamma {KP}({qd} - {q}_i) + {u}_{{i-1}} = {g}({q}_i)$:",
        "",
        f"| $i$ | ${q}_i$ [rad] | ${u}_i$ [N m] | $\\|{q}_i - {qd}\\|$ |",
        "|---|---|---|---|",
        table,
        "",
        f"**5.** A limit $({q}^*, {u}^*)$ has ${u}^* = {g}({q}^*)$, and then $\\gamma {KP}({qd} - {q}^*) = {S['zero']}$: "
        f"${q}_\\infty = {qd}$ and ${u}_\\infty = {g}({qd}) = {_value(lib.u_limit)}$ N m.",
        "",
        f"**6.** For $i \\ge 2$, $\\gamma {KP}({qd} - {q}_i) = {g}({q}_i) - {g}({q}_{{i-1}})$, so $\\gamma {lam}\\|{q}_i - {qd}\\| "
        f"\\le \\alpha\\|{q}_i - {q}_{{i-1}}\\| \\le \\alpha(\\|{q}_i - {qd}\\| + \\|{q}_{{i-1}} - {qd}\\|)$ and "
        f"$\\rho = \\alpha/(\\gamma {lam} - \\alpha) = {num(lib.alpha)}/({gl_min:g} - {num(lib.alpha)}) = {num(lib.rho)}$: "
        f"a contraction, since $\\gamma {lam} > 2\\alpha$.",
        "",
    ]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def draw_figure(fig, params, sol=None) -> None:
    """The arm at q_d and, faint, at q_0, with the gravity arrow."""
    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    reach = sum(params.lengths)
    draw_base(ax, size=0.12 * reach)
    draw_planar_arm(ax, params.q_0, params.lengths, color="#999999", alpha=0.5)
    draw_planar_arm(ax, params.q_d, params.lengths, color="#1f4e79", label_joints=True)
    ax.plot([], [], color="#1f4e79", lw=3, label="set point $q_d$")
    ax.plot([], [], color="#999999", lw=3, alpha=0.5, label="initial $q_0$")
    lim = reach * 1.15
    corner = np.array([-lim + 0.1 * reach, lim - 0.1 * reach])
    ax.annotate("", xy=corner + [0, -0.3 * reach], xytext=corner, arrowprops=dict(arrowstyle="->", lw=1.5))
    ax.annotate("$g$", corner + [0, -0.3 * reach], xytext=(5, 0), textcoords="offset points", fontsize=10)
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
