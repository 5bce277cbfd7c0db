"""The words of family ex8 (Cartesian impedance control of a 2R arm in contact with an elastic wall,
``helpers.exercises.impedance``): its title, statement, worked solution and figure, and how the wall is
named and written.

``params`` is the family's draw (the 2R arm and its plane, the wall's normal axis, side, x_e and k_e, the
gains M_d, D_d, K_d, the reference p_d, the start p0 and the instant q, qd, F), ``sol`` its solution (the
printed coefficients a1 ... a5, the state at the instant, Lambda, the two torques, zeta, the critical
d_n, omega_n and the rest position and force); the formulas are those of ``control.impedance``.
"""
from __future__ import annotations

import numpy as np

from helpers.statements.wording import column, matrix, num, row, verified_list
from helpers.ui.drawing import planar_joint_positions

AXIS_NAMES = ("x_0", "y_0")               # the wall's normal axis (params.axis 0 or 1), as the words name it


def wall_force_text(params) -> str:
    r"""TeX of the normal force inside the wall, -k_e (p_n - x_e), with the sign of x_e written out:
    ``-k_e\,(p_x - 0.48)``, ``-k_e\,(p_x + 0.48)`` for x_e = -0.48, ``-k_e\,p_x`` for x_e = 0."""
    p = f"p_{{{AXIS_NAMES[params.axis][0]}}}"
    if params.x_e == 0:
        return f"-k_e\\,{p}"
    return f"-k_e\\,({p} {'-' if params.x_e > 0 else '+'} {abs(params.x_e):g})"


def wall_text(params, tex: bool = True) -> str:
    name = AXIS_NAMES[params.axis] if tex else AXIS_NAMES[params.axis].replace("_", "")
    op = (r"\geq" if params.side > 0 else r"\leq") if tex else ("≥" if params.side > 0 else "≤")
    return f"{name} {op} {params.x_e:g}"


def title(params, sol=None) -> str:
    plane = "vertical plane" if params.g0 else "horizontal plane"
    return f"Impedance control of a 2R arm in contact: wall {wall_text(params, tex=False)} m, {plane}"


def figure_alt(params, sol=None) -> str:
    plane = "a vertical plane with gravity along minus y0" if params.g0 else "a horizontal plane"
    return (f"The 2R arm (links {params.lengths[0]:g} m and {params.lengths[1]:g} m) in {plane}, at rest with its end "
            f"effector on the surface of the wall {wall_text(params, tex=False)} m, drawn as a hatched region, at "
            f"p0 = ({params.p0[0]:g}, {params.p0[1]:g}) m; the reference p_d = ({params.p_d[0]:g}, {params.p_d[1]:g}) m "
            f"is marked inside the wall, with the wall's normal force direction as an arrow.")


def statement(params, sol) -> str:
    n, t = params.axis, 1 - params.axis
    a = sol.coefficients
    where = (r"in a vertical plane: gravity acts along $-\boldsymbol y_0$ with $g_0 = 9.81$ m/s$^2$" if params.g0
             else "in a horizontal plane: no gravity acts")
    lines = [
        f"A planar 2R arm with link lengths $l_1 = {params.lengths[0]:g}$ m, $l_2 = {params.lengths[1]:g}$ m moves {where}. "
        "Its dynamic model $\\boldsymbol M(\\boldsymbol q)\\ddot{\\boldsymbol q} + \\boldsymbol c(\\boldsymbol q, \\dot{\\boldsymbol q}) "
        "+ \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau + \\boldsymbol J^T(\\boldsymbol q)\\boldsymbol F$ (D-H angles $q_1, q_2$, "
        "$c_{12} = \\cos(q_1 + q_2)$) has",
        "",
        r"$$ \boldsymbol M = \begin{pmatrix} a_1 + 2a_2\cos q_2 & a_3 + a_2\cos q_2 \\ a_3 + a_2\cos q_2 & a_3 \end{pmatrix}, $$",
        "",
        r"$$ \boldsymbol c = a_2\sin q_2\begin{pmatrix} -(2\dot q_1\dot q_2 + \dot q_2^2) \\ \dot q_1^2 \end{pmatrix},\quad "
        r"\boldsymbol g = \begin{pmatrix} a_4\cos q_1 + a_5 c_{12} \\ a_5 c_{12} \end{pmatrix} $$",
        "",
        f"with $a_1 = {num(a[0], 6)}$, $a_2 = {num(a[1], 6)}$, $a_3 = {num(a[2], 6)}$ kg m$^2$, "
        f"$a_4 = {num(a[3], 6)}$, $a_5 = {num(a[4], 6)}$ N m. "
        "$\\boldsymbol p(\\boldsymbol q) = (l_1c_1 + l_2c_{12},\\ l_1s_1 + l_2s_{12})$ is the end-effector position in frame 0 and "
        "$\\boldsymbol J = \\partial\\boldsymbol p/\\partial\\boldsymbol q$.",
        "",
        f"An elastic wall of stiffness $k_e = {params.k_e:g}$ N/m fills the half-plane ${wall_text(params)}$ m. Inside it "
        f"the wall pushes the end effector back along its normal ${AXIS_NAMES[n]}$: $F_{{{AXIS_NAMES[n][0]}}} = "
        f"{wall_force_text(params)}$, $F_{{{AXIS_NAMES[t][0]}}} = 0$ (frictionless); "
        "outside, $\\boldsymbol F = \\boldsymbol 0$. Here $\\boldsymbol F$ is always **the force that the wall exerts on the end "
        "effector**, in frame 0.",
        "",
        "The impedance controller has the error $\\boldsymbol e = \\boldsymbol p - \\boldsymbol p_d$ and aims at the closed-loop "
        "behaviour $\\boldsymbol M_d\\ddot{\\boldsymbol e} + \\boldsymbol D_d\\dot{\\boldsymbol e} + \\boldsymbol K_d\\boldsymbol e = \\boldsymbol F$, "
        f"with a constant reference $\\boldsymbol p_d = {row(params.p_d, 3)}$ m ($\\dot{{\\boldsymbol p}}_d = \\ddot{{\\boldsymbol p}}_d = \\boldsymbol 0$) "
        f"and, in frame 0, $\\boldsymbol M_d = \\mathrm{{diag}}{row(params.m_d, 0)}$ kg, "
        f"$\\boldsymbol D_d = \\mathrm{{diag}}{row(params.d_d, 1)}$ N s/m, $\\boldsymbol K_d = \\mathrm{{diag}}{row(params.k_d, 0)}$ N/m.",
        "",
        f"At one instant the arm is at $\\boldsymbol q = {row(params.q, 3)}$ rad with $\\dot{{\\boldsymbol q}} = {row(params.qd, 2)}$ rad/s, "
        f"in contact; the force sensor measures $\\boldsymbol F = {row(params.F, 1)}$ N.",
        "",
        "Asked (SI units; vectors and matrices in frame 0, a matrix row by row; give 4 significant digits):",
        "",
        "1. the Cartesian inertia $\\boldsymbol\\Lambda(\\boldsymbol q)$ [kg] at that instant;",
        "2. the torque $\\boldsymbol\\tau$ [N m] of the impedance law **with force measurement** that gives exactly the "
        "closed loop above (with the given $\\boldsymbol M_d$);",
        "3. the torque $\\boldsymbol\\tau$ [N m] of the law **without force measurement**: the law of question 2 with "
        "$\\boldsymbol M_d$ replaced by $\\boldsymbol\\Lambda(\\boldsymbol q)$, so that $\\boldsymbol F$ drops out, keeping every other term "
        "(the closed loop is then $\\boldsymbol\\Lambda(\\boldsymbol q)\\ddot{\\boldsymbol e} + \\boldsymbol D_d\\dot{\\boldsymbol e} + \\boldsymbol K_d\\boldsymbol e = \\boldsymbol F$);",
        f"4. with the law of question 2 and the end effector in contact, the closed-loop dynamics along the normal ${AXIS_NAMES[n]}$: "
        f"its damping ratio $\\zeta$ with the given $D_d$ (dimensionless);",
        f"5. the value of the normal damping $d_{{d,n}}$ (the ${AXIS_NAMES[n]}$ entry of $\\boldsymbol D_d$) [N s/m] that makes this "
        "contact response critically damped;",
        "6. the rest position $\\boldsymbol x_{ss}$ [m] that the end effector reaches (it stays in contact);",
        "7. the contact force $\\boldsymbol F_{ss}$ [N] at rest (the wall's force on the end effector).",
        "",
        f"(The figure shows the arm at rest with its end effector on the wall's surface at $\\boldsymbol p_0 = {row(params.p0, 3)}$ m, "
        "from where, under the law of question 2 with the critical normal damping $d_{d,n}$ of question 5 "
        "(the other gains as given), it settles at the rest position of questions 6 and 7.)",
    ]
    return "\n".join(lines) + "\n"


def solution_text(params, sol, checks=()) -> str:
    n = params.axis
    m_n, d_n, k_n = params.normal
    s = sol.state
    lines = [
        f"**Instant.** $\\boldsymbol p(\\boldsymbol q) = {row(s.e + np.array(params.p_d))}$ m, "
        f"$\\boldsymbol e = {row(s.e)}$ m, $\\dot{{\\boldsymbol e}} = \\boldsymbol J\\dot{{\\boldsymbol q}} = {row(s.ed)}$ m/s, "
        f"$\\dot{{\\boldsymbol J}}\\dot{{\\boldsymbol q}} = {row(s.Jdot_qd)}$ m/s$^2$,",
        "",
        f"$$ \\boldsymbol M = {matrix(s.M)},\\quad \\boldsymbol J = {matrix(s.J)}, $$",
        "",
        f"$$ \\boldsymbol c = {column(s.c)},\\quad \\boldsymbol g = {column(s.g)}. $$",
        "",
        f"**1.** $\\boldsymbol\\Lambda = (\\boldsymbol J\\boldsymbol M^{{-1}}\\boldsymbol J^T)^{{-1}} = \\boldsymbol J^{{-T}}\\boldsymbol M\\boldsymbol J^{{-1}} = {matrix(sol.Lambda)}$ kg.",
        "",
        "**2.** Asking $\\ddot{\\boldsymbol p} = \\boldsymbol M_d^{-1}(\\boldsymbol F - \\boldsymbol D_d\\dot{\\boldsymbol e} - \\boldsymbol K_d\\boldsymbol e)$ "
        "and solving the model with $\\ddot{\\boldsymbol q} = \\boldsymbol J^{-1}(\\ddot{\\boldsymbol p} - \\dot{\\boldsymbol J}\\dot{\\boldsymbol q})$:",
        "",
        "$$ \\boldsymbol\\tau = \\boldsymbol M\\boldsymbol J^{-1}\\left(\\boldsymbol M_d^{-1}(\\boldsymbol F - \\boldsymbol D_d\\dot{\\boldsymbol e} - "
        "\\boldsymbol K_d\\boldsymbol e) - \\dot{\\boldsymbol J}\\dot{\\boldsymbol q}\\right) + \\boldsymbol c + \\boldsymbol g - \\boldsymbol J^T\\boldsymbol F "
        f"= {column(sol.tau_force)}\\ \\text{{N m}}. $$",
        "",
        "**3.** With $\\boldsymbol M_d = \\boldsymbol\\Lambda$, $\\boldsymbol M\\boldsymbol J^{-1}\\boldsymbol\\Lambda^{-1} = \\boldsymbol J^T$ and the "
        "force terms cancel:",
        "",
        "$$ \\boldsymbol\\tau = -\\boldsymbol M\\boldsymbol J^{-1}\\dot{\\boldsymbol J}\\dot{\\boldsymbol q} + \\boldsymbol c + \\boldsymbol g - "
        f"\\boldsymbol J^T(\\boldsymbol K_d\\boldsymbol e + \\boldsymbol D_d\\dot{{\\boldsymbol e}}) = {column(sol.tau_no_force)}\\ \\text{{N m}}. $$",
        "",
        f"**4.** In contact, along ${AXIS_NAMES[n]}$ the wall adds its spring: $m_d\\ddot e_n + d_d\\dot e_n + k_d e_n = "
        f"-k_e(p_n - x_e)$, i.e. $m_d\\ddot y + d_d\\dot y + (k_d + k_e)y = 0$ for $y = p_n - x_{{ss,n}}$, with "
        f"$\\omega_n = \\sqrt{{(k_d + k_e)/m_d}} = {num(sol.omega)}$ rad/s and "
        f"$\\zeta = d_d/(2\\sqrt{{m_d(k_d + k_e)}}) = {num(d_n, 1)}/(2\\sqrt{{{m_n:g}\\cdot{k_n + params.k_e:g}}}) = {num(sol.zeta)}$.",
        "",
        f"**5.** $\\zeta = 1$: $d_{{d,n}} = 2\\sqrt{{m_d(k_d + k_e)}} = {num(sol.d_crit)}$ N s/m (not $2\\sqrt{{m_d k_d}}$, "
        "the free-motion value): the characteristic polynomial has the double root $-\\omega_n$.",
        "",
        f"**6-7.** At rest $\\boldsymbol K_d\\boldsymbol e = \\boldsymbol F$. Along the normal $k_d(x - x_d) = -k_e(x - x_e)$: "
        f"$x_{{ss}} = (k_d x_d + k_e x_e)/(k_d + k_e) = {num(sol.x_ss[n])}$ m; along the tangent $\\boldsymbol F = 0$ and $x_{{ss}} = x_d$. "
        f"So $\\boldsymbol x_{{ss}} = {row(sol.x_ss)}$ m and $\\boldsymbol F_{{ss}} = {row(sol.F_ss, 3)}$ N, of magnitude "
        f"$\\frac{{k_d k_e}}{{k_d + k_e}}|x_d - x_e|$ (the two springs in series).",
        "",
    ]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def draw_figure(fig, params, sol=None) -> None:
    """The arm at q0 on the wall's surface, the wall hatched, p_d and the normal force direction."""
    from matplotlib.patches import Rectangle

    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    q0 = params.q0
    pts = planar_joint_positions(q0, params.lengths)
    reach = sum(params.lengths)
    lo, hi = np.full(2, -reach - 0.15), np.full(2, reach + 0.15)
    n = params.axis
    start, size = lo.copy(), hi - lo
    if params.side > 0:
        start[n], size[n] = params.x_e, hi[n] - params.x_e
    else:
        size[n] = params.x_e - lo[n]
    ax.add_patch(Rectangle(start, size[0], size[1], facecolor="#d5d8dc", edgecolor="#566573", hatch="//", lw=0.0,
                           label=f"wall ${wall_text(params)}$, $k_e = {params.k_e:g}$ N/m"))
    line = np.array([lo, hi])
    line[:, n] = params.x_e
    ax.plot(line[:, 0], line[:, 1], color="#566573", lw=1.5)
    draw_base(ax)
    draw_planar_arm(ax, q0, params.lengths, label_joints=True)
    ax.plot(*params.p_d, marker="x", ms=10, mew=2.5, color="#c0392b", ls="none", label=r"reference $p_d$")
    arrow = -params.side * 0.25 * np.eye(2)[n]
    ax.annotate("", xy=pts[-1] + arrow, xytext=pts[-1], arrowprops=dict(arrowstyle="->", color="#c0392b", lw=1.8))
    ax.annotate("$F$", pts[-1] + arrow, xytext=(4, 4), textcoords="offset points", fontsize=10, color="#c0392b")
    if params.g0:
        corner = np.array([lo[0] + 0.12, hi[1] - 0.1])
        ax.annotate("", xy=corner + [0, -0.3], xytext=corner, arrowprops=dict(arrowstyle="->", lw=1.5))
        ax.annotate("$g$", corner + [0, -0.3], xytext=(5, 0), textcoords="offset points", fontsize=10)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=7, framealpha=0.9)
