"""The words of family ex14 (hybrid force/velocity control of a 2R arm on a straight surface,
``helpers.exercises.hybrid``): its title, statement, worked solution and figure, and how the surface is
written.

``params`` is the family's draw (the 2R arm and its plane, the surface by two points or by a point and an
angle, q, v_t, f_n, k_e, the gains and the misalignment delta), ``sol`` its solution (the task frame t, n,
the hybrid command J, J_t, qd, tau and g, the gravity coefficients a4, a5, and the misaligned steady
state f_ss, v_ss); the formulas are those of ``control.hybrid``.
"""
from __future__ import annotations

import math

import numpy as np

from helpers.control import hybrid as hy
from helpers.statements.wording import column, matrix, num, row, verified_list
from helpers.ui.drawing import planar_joint_positions


def surface_text(params, tex: bool = True) -> str:
    if params.given == "points":
        if tex:
            return (f"the straight line through $\\boldsymbol p_a = {row(params.p_a, 2)}$ m and "
                    f"$\\boldsymbol p_b = {row(params.p_b, 2)}$ m")
        return f"the line through ({params.p_a[0]:g}, {params.p_a[1]:g}) and ({params.p_b[0]:g}, {params.p_b[1]:g}) m"
    if tex:
        return (f"the straight line through $\\boldsymbol o = {row(params.p_a, 2)}$ m at the angle "
                f"$\\beta = {params.beta_deg:g}^\\circ$ from $\\boldsymbol x_0$ (counterclockwise)")
    return f"the line through ({params.p_a[0]:g}, {params.p_a[1]:g}) m at {params.beta_deg:g} deg"


def title(params, sol=None) -> str:
    plane = "vertical plane" if params.g0 else "horizontal plane"
    return (f"Hybrid force/velocity control of a 2R on {surface_text(params, tex=False)}: slide at "
            f"{params.v_t:g} m/s, push {-params.f_n:g} N, {plane}")


def figure_alt(params, sol=None) -> str:
    plane = "a vertical plane with gravity along minus y0" if params.g0 else "a horizontal plane"
    return (f"The 2R arm (links {params.lengths[0]:g} m and {params.lengths[1]:g} m) in {plane}, at "
            f"q = ({params.q[0]:g}, {params.q[1]:g}) rad with its end effector on the surface, {surface_text(params, tex=False)}, "
            "drawn with the wall hatched on its far side; at the contact point the arrows t (along the surface) and n "
            f"(normal, toward the robot), and dashed the controller's frame turned by delta = {params.delta_deg:g} deg.")


def statement(params, sol) -> str:
    where = (r"in a vertical plane: gravity acts along $-\boldsymbol y_0$ with $g_0 = 9.81$ m/s$^2$" if params.g0
             else "in a horizontal plane: no gravity acts")
    if params.g0:
        a4, a5 = sol.gravity_coefficients
        gravity = (f"Its gravity torque is $\\boldsymbol g(\\boldsymbol q) = (a_4 c_1 + a_5 c_{{12}},\\ a_5 c_{{12}})$ with "
                   f"$a_4 = {num(a4, 6)}$, $a_5 = {num(a5, 6)}$ N m ($c_1 = \\cos q_1$, $c_{{12}} = \\cos(q_1 + q_2)$).")
    else:
        gravity = r"In this plane $\boldsymbol g(\boldsymbol q) = \boldsymbol 0$."
    sense = "along $+\\boldsymbol t$" if params.v_t > 0 else "that is, along $-\\boldsymbol t$"
    lines = [
        f"A planar 2R arm with link lengths $l_1 = {params.lengths[0]:g}$ m, $l_2 = {params.lengths[1]:g}$ m (D-H angles "
        "$q_1, q_2$; $\\boldsymbol p(\\boldsymbol q) = (l_1c_1 + l_2c_{12},\\ l_1s_1 + l_2s_{12})$ in frame 0, "
        f"$\\boldsymbol J = \\partial\\boldsymbol p/\\partial\\boldsymbol q$) moves {where}. {gravity} "
        f"(Its masses $m = {row(params.masses, 1)}$ kg, CoM distances $d = {row(params.com, 2)}$ m and inertias "
        f"$I = {row(params.inertia, 3)}$ kg m$^2$ enter only the dynamic question 5.)",
        "",
        f"Its end effector touches a frictionless straight surface, {surface_text(params)}; the base (the origin) is on the "
        "robot's side of it. **The task frame**: $\\boldsymbol n$ is the unit normal of the surface pointing out of it "
        "toward the robot (the base's side), $\\boldsymbol t$ the unit vector along the surface such that "
        "$\\boldsymbol n$ is $\\boldsymbol t$ turned by $+90^\\circ$ ($(\\boldsymbol t, \\boldsymbol n)$ right-handed); "
        "$\\boldsymbol R_t = [\\boldsymbol t\\ \\boldsymbol n]$, and the task coordinates are "
        "$\\boldsymbol x = \\boldsymbol R_t^T(\\boldsymbol p - \\boldsymbol p_s)$ for a point $\\boldsymbol p_s$ of the surface. "
        "**Forces**: $\\boldsymbol f = (f_t, f_n)$ is the force that **the robot applies on the surface**, in the task "
        "frame, so pushing on the surface means $f_n < 0$.",
        "",
        f"The task: slide along the surface at $v_t = {params.v_t:g}$ m/s ({sense}) while pushing on it with "
        f"{-params.f_n:g} N, i.e. $f_n = {params.f_n:g}$ N; $\\boldsymbol S_v = \\mathrm{{diag}}(1, 0)$, "
        "$\\boldsymbol S_f = \\mathrm{diag}(0, 1)$, $\\boldsymbol v_d = (v_t, 0)$, $\\boldsymbol f_d = (0, f_n)$. "
        f"The arm is at $\\boldsymbol q = {row(params.q, 3)}$ rad, elbow {'up' if params.elbow > 0 else 'down'} "
        f"($q_2 {'>' if params.elbow > 0 else '<'} 0$), with the end effector on the surface (to the rounding of $\\boldsymbol q$).",
        "",
        "Asked (SI units; vectors in frame 0 unless said otherwise, a matrix row by row; **give 4 significant digits**):",
        "",
        "1. the unit vectors $\\boldsymbol t$ and $\\boldsymbol n$ in frame 0: the directions of the constraints (natural "
        "$\\dot x_n = 0$, $f_t = 0$; artificial $\\dot x_t = v_t$, $f_n = f_d$);",
        "2. the task-frame Jacobian $\\boldsymbol J_t(\\boldsymbol q)$ [m], with $\\dot{\\boldsymbol x} = \\boldsymbol J_t\\dot{\\boldsymbol q}$;",
        "3. the joint velocity $\\dot{\\boldsymbol q}$ [rad/s] that moves the end effector along the surface at $v_t$ with no "
        "normal velocity (ideal velocity control);",
        "4. the joint torque $\\boldsymbol\\tau$ [N m] that keeps the arm at rest at $\\boldsymbol q$ while it applies "
        f"$\\boldsymbol f_d$ on the surface (a static balance{', gravity included' if params.g0 else ''}).",
        "",
        "5. **Dynamics.** The model in contact is $\\boldsymbol M\\ddot{\\boldsymbol q} + \\boldsymbol c + \\boldsymbol g = "
        "\\boldsymbol\\tau - \\boldsymbol J_t^T\\boldsymbol f$, and the surface is elastic: $f_n = k_e x_n$ while "
        f"$x_n = \\boldsymbol n\\cdot(\\boldsymbol p - \\boldsymbol p_s) < 0$, with $k_e = {params.k_e:g}$ N/m, and $f_t = 0$. "
        "The hybrid controller, with the force $\\boldsymbol f$ measured, is",
        "",
        "$$ \\boldsymbol\\tau = \\boldsymbol M\\boldsymbol J_t^{-1}(\\boldsymbol a - \\dot{\\boldsymbol J}_t\\dot{\\boldsymbol q}) + "
        "\\boldsymbol c + \\boldsymbol g + \\boldsymbol J_t^T\\boldsymbol f,\\qquad \\boldsymbol a = \\boldsymbol S_v k_v"
        "(\\boldsymbol v_d - \\dot{\\boldsymbol x}) + \\boldsymbol S_f\\left(k_f(\\boldsymbol f_d - \\boldsymbol f) - k_d\\dot{\\boldsymbol x}\\right) $$",
        "",
        f"with $k_v = {params.k_v:g}$ 1/s, $k_f = {params.k_f:g}$ m/(s$^2$ N), $k_d = {params.k_d:g}$ 1/s. But the controller's "
        f"task frame is **misaligned** by $\\delta = {params.delta_deg:g}^\\circ$: it uses $\\boldsymbol t' = \\cos\\delta\\,\\boldsymbol t + "
        "\\sin\\delta\\,\\boldsymbol n$, $\\boldsymbol n' = -\\sin\\delta\\,\\boldsymbol t + \\cos\\delta\\,\\boldsymbol n$ in place of "
        "$(\\boldsymbol t, \\boldsymbol n)$ (its $\\boldsymbol J_t$, $\\dot{\\boldsymbol x}$ and $\\boldsymbol f$ are those of "
        "$[\\boldsymbol t'\\ \\boldsymbol n']$, the measured force in its own axes). Once the arm slides in contact at a "
        "constant velocity, give the steady normal force $f_{n,ss}$ [N] that the robot applies on the surface "
        "(its component along the true $\\boldsymbol n$, robot on surface: negative while pushing).",
        "",
        "(The figure shows the arm at $\\boldsymbol q$ with $\\boldsymbol t$, $\\boldsymbol n$ and, dashed, the controller's "
        "$\\boldsymbol t'$, $\\boldsymbol n'$.)",
    ]
    return "\n".join(lines) + "\n"


def solution_text(params, sol, checks=()) -> str:
    h, surface = sol.hybrid, sol.surface
    alpha = math.degrees(surface.alpha)
    d = params.delta
    kd_kf = params.k_d / params.k_f
    if params.given == "points":
        first = ("$\\boldsymbol p_b - \\boldsymbol p_a$ gives the line's direction; its normal is $\\pm$ that direction turned by "
                 "$90^\\circ$, and $\\boldsymbol n$ is the one with $\\boldsymbol n\\cdot(\\boldsymbol 0 - \\boldsymbol p_a) > 0$ (toward the base)")
    else:
        first = ("the line's direction is $\\pm(\\cos\\beta, \\sin\\beta)$; its normal is $\\pm(-\\sin\\beta, \\cos\\beta)$, and "
                 "$\\boldsymbol n$ is the one with $\\boldsymbol n\\cdot(\\boldsymbol 0 - \\boldsymbol o) > 0$ (toward the base)")
    constraints = hy.constraints(2)
    lines = [
        f"**1.** {first}; then $\\boldsymbol t$ is $\\boldsymbol n$ turned by $-90^\\circ$, $\\boldsymbol t = (n_y, -n_x)$:",
        "",
        f"$$ \\boldsymbol t = {column(sol.t)},\\quad \\boldsymbol n = {column(sol.n)},\\quad \\alpha = \\operatorname{{atan2}}(t_y, t_x) = "
        f"{num(alpha, 2)}^\\circ. $$",
        "",
        f"The base is at $\\boldsymbol n\\cdot(\\boldsymbol 0 - \\boldsymbol p_s) = {num(surface.normal_coordinate(np.zeros(2)))}$ m "
        "from the surface. Natural constraints (the surface): " + ", ".join(f"${c}$" for c in constraints["natural"]).replace("xd_n", "\\dot x_n")
        + "; artificial (the task): " + ", ".join(f"${c}$" for c in constraints["artificial"]).replace("xd_t", "\\dot x_t")
        + ". Velocity is controlled along $\\boldsymbol t$ ($\\boldsymbol S_v$), force along $\\boldsymbol n$ ($\\boldsymbol S_f$).",
        "",
        f"**2.** $\\boldsymbol R_t = [\\boldsymbol t\\ \\boldsymbol n] = {matrix(h.R_t)}$ and, at $\\boldsymbol q$,",
        "",
        f"$$ \\boldsymbol J = {matrix(h.J)},\\quad \\boldsymbol J_t = \\boldsymbol R_t^T\\boldsymbol J = {matrix(sol.J_t)}\\ \\text{{m}} $$",
        "",
        "(its rows are $\\boldsymbol t^T\\boldsymbol J$ and $\\boldsymbol n^T\\boldsymbol J$: the end effector's velocity along and across the surface).",
        "",
        f"**3.** $\\dot{{\\boldsymbol q}} = \\boldsymbol J_t^{{-1}}\\boldsymbol S_v\\boldsymbol v_d = \\boldsymbol J_t^{{-1}}{column((params.v_t, 0.0), 2)} = "
        f"{column(sol.qd)}$ rad/s; indeed $\\boldsymbol J\\dot{{\\boldsymbol q}} = {row(h.J @ sol.qd)}$ m/s $= v_t\\boldsymbol t$.",
        "",
        "**4.** The surface pushes back on the robot with $-\\boldsymbol R_t\\boldsymbol f$; at rest "
        "$\\boldsymbol\\tau - \\boldsymbol g - \\boldsymbol J^T\\boldsymbol R_t\\boldsymbol f = \\boldsymbol 0$, so "
        "$\\boldsymbol\\tau = \\boldsymbol J_t^T\\boldsymbol S_f\\boldsymbol f_d + \\boldsymbol g(\\boldsymbol q)$ with "
        f"$\\boldsymbol J_t^T\\boldsymbol S_f\\boldsymbol f_d = f_n\\boldsymbol J^T\\boldsymbol n = {column(h.tau_force)}$ N m"
        + (f" and $\\boldsymbol g(\\boldsymbol q) = {column(sol.g)}$ N m" if params.g0 else " (no gravity)")
        + f": $\\boldsymbol\\tau = {column(sol.tau)}$ N m.",
        "",
        "**5.** The law linearizes the arm exactly in the controller's frame, $\\ddot{\\boldsymbol x}' = \\boldsymbol a$ (it cancels the "
        "whole measured force). Along $\\boldsymbol t'$: $\\dot u = k_v(v_t - u)$, so $u = \\dot x'_t \\to v_t$. Along $\\boldsymbol n'$ "
        "the sensor reads $f'_n = f_n\\cos\\delta$ (and $f'_t = f_n\\sin\\delta$, ignored by $\\boldsymbol S_f$): "
        "$\\dot w = k_f(f_d - f_n\\cos\\delta) - k_d w$ for $w = \\dot x'_n$. Sliding in contact, the true normal velocity "
        "$\\dot x_n = \\sin\\delta\\,u + \\cos\\delta\\,w$ is zero, so $w = -v_t\\tan\\delta$, and at rest $k_f(f_d - f_n\\cos\\delta) = k_d w$:",
        "",
        "$$ f_{n,ss} = \\frac{f_d}{\\cos\\delta} + \\frac{k_d}{k_f}\\,\\frac{v_t\\sin\\delta}{\\cos^2\\delta} = "
        f"\\frac{{{params.f_n:g}}}{{\\cos({params.delta_deg:g}^\\circ)}} + {num(kd_kf, 2)}\\cdot\\frac{{({params.v_t:g})\\sin({params.delta_deg:g}^\\circ)}}"
        f"{{\\cos^2({params.delta_deg:g}^\\circ)}} = {num(sol.f_ss)}\\ \\text{{N}}, $$",
        "",
        f"$$ \\dot x_{{t,ss}} = \\cos\\delta\\,u - \\sin\\delta\\,w = \\frac{{v_t}}{{\\cos\\delta}} = {num(sol.v_ss, 6)}\\ \\text{{m/s}}. $$",
        "",
        f"The force error $f_{{n,ss}} - f_d = {num(sol.f_ss - params.f_n)}$ N is bounded (about $(k_d/k_f)v_t\\delta$ for small $\\delta$) "
        f"and does not depend on $k_e$ for fixed gains; the contact holds since $f_{{n,ss}} < 0$. The loop settles with "
        f"$s^2 + k_d s + k_f k_e\\cos^2\\delta$ (rate {num(hy.slowest_rate(params.gains, params.k_e, d), 2)} 1/s at the slowest, with $k_v$). "
        "A pure velocity command in the misaligned frame would instead drive the end effector into (or off) the surface at "
        f"$v_t\\sin\\delta$, a force growing as $k_e v_t\\sin\\delta = {num(hy.kinematic_force_rate(params.v_t, d, params.k_e), 1)}$ N/s.",
        "",
    ]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def draw_figure(fig, params, sol=None) -> None:
    """The arm at q on the surface (the wall hatched beyond it), t and n at the contact, the controller's t', n' dashed."""
    from matplotlib.patches import Polygon

    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    surface = params.surface
    q = np.array(params.q)
    pts = planar_joint_positions(q, params.lengths)
    reach = sum(params.lengths)
    lo, hi = np.full(2, -reach - 0.2), np.full(2, reach + 0.2)
    t, n = surface.t, surface.n
    foot = surface.o + float(t @ (np.zeros(2) - surface.o)) * t
    span = 3 * reach
    a, b = foot - span * t, foot + span * t
    ax.add_patch(Polygon([a, b, b - span * n, a - span * n], closed=True, facecolor="#d5d8dc", edgecolor="#566573",
                         hatch="//", lw=0.0, label=f"wall, $k_e = {params.k_e:g}$ N/m"))
    ax.plot([a[0], b[0]], [a[1], b[1]], color="#566573", lw=1.5)
    if params.given == "points":
        ax.plot(*np.array([params.p_a, params.p_b]).T, marker="s", ms=6, color="#566573", ls="none",
                label=r"$p_a$, $p_b$")
    else:
        ax.plot(*params.p_a, marker="s", ms=6, color="#566573", ls="none", label=r"$o$")
    draw_base(ax)
    draw_planar_arm(ax, q, params.lengths, label_joints=True)
    tip, size = pts[-1], 0.3
    for vec, name, color in ((t, "t", "#1f77b4"), (n, "n", "#c0392b")):
        ax.annotate("", xy=tip + size * vec, xytext=tip, arrowprops=dict(arrowstyle="->", color=color, lw=2))
        ax.annotate(f"${name}$", tip + size * vec, xytext=(4, 4), textcoords="offset points", fontsize=11, color=color)
    frame = surface.rotated(params.delta)
    for vec, name, color in ((frame.t, "t'", "#1f77b4"), (frame.n, "n'", "#c0392b")):
        ax.annotate("", xy=tip + 1.5 * size * vec, xytext=tip,
                    arrowprops=dict(arrowstyle="->", color=color, lw=1.0, ls="--", alpha=0.8))
        ax.annotate(f"${name}$", tip + 1.5 * size * vec, xytext=(4, -10), textcoords="offset points", fontsize=9,
                    color=color, alpha=0.8)
    ax.plot([], [], ls="--", color="0.3", label=f"controller's $t'$, $n'$ ($\\delta = {params.delta_deg:g}^\\circ$)")
    if params.g0:
        corner = np.array([lo[0] + 0.12, hi[1] - 0.1])
        ax.annotate("", xy=corner + [0, -0.3], xytext=corner, arrowprops=dict(arrowstyle="->", lw=1.5))
        ax.annotate("$g$", corner + [0, -0.3], xytext=(5, 0), textcoords="offset points", fontsize=10)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=7, framealpha=0.9)
