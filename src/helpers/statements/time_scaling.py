"""The words of family ex6 (minimum time scaling under torque bounds, ``helpers.exercises.time_scaling``):
its title, statement, worked solution and figure, the units of its torques and its timing laws in text.

``params`` is the family's draw (the robot ``kinds``, its plane ``gravity``, the link values, the
rest-to-rest motion q_start -> q_end along a ``law`` in the nominal duration T, the bounds tau_max),
``sol`` its solution (the minimum scaling ``scaling`` of ``control.time_scaling``, tau, a and g at
s = 0, 1/4, 1/2 for the nominal T, and a, g at the binding instant s*).
"""
from __future__ import annotations

import numpy as np

from helpers.robots import planar_pair as pair
from helpers.statements.planar_pair import figure_points, latex_pair
from helpers.statements.wording import num, row, verified_list


def units_of(kinds: str) -> tuple[str, str]:
    """The units of the torques (forces, for a prismatic joint) of the robot ``kinds``."""
    return tuple("N m" if k == "R" else "N" for k in kinds)


def vector_unit(kinds: str) -> str:
    """The unit of the torque vector: the joints' common unit, else both."""
    u = units_of(kinds)
    return u[0] if u[0] == u[1] else f"({u[0]}, {u[1]})"


def title(params, sol=None) -> str:
    plane = "vertical plane" if params.gravity else "horizontal plane"
    return f"Minimum time scaling under torque bounds: {params.kinds}, {params.law}, {plane}"


def figure_alt(params, sol=None) -> str:
    where = "in a vertical plane, gravity pointing down" if params.gravity else "in a horizontal plane, no gravity"
    return (f"The {params.kinds} robot {where}, drawn at its start configuration q = ({params.q_start[0]:g}, "
            f"{params.q_start[1]:g}) in full and, faded, at its end configuration q = ({params.q_end[0]:g}, "
            f"{params.q_end[1]:g}), with the centres of mass as red dots")


def draw_figure(fig, params, sol=None) -> None:
    """The robot at q_start (full) and q_end (faded), in its plane (``ui.drawing.draw_two_joint_robot``)."""
    from helpers.ui.drawing import draw_two_joint_robot

    ax = fig.add_subplot()
    limits = []
    for q, alpha in ((params.q_end, 0.3), (params.q_start, 1.0)):
        pts = figure_points(params, q)
        artists = draw_two_joint_robot(ax, params.kinds, pts["base"], pts["joint2"], pts["tip"], pts["axes"],
                                       pts["coms"], pts["gravity"] if alpha == 1.0 else None, annotate=alpha == 1.0)
        for artist in artists:
            artist.set_alpha(alpha)
        limits.append((*ax.get_xlim(), *ax.get_ylim()))
    L = np.array(limits)
    ax.set_xlim(L[:, 0].min(), L[:, 1].max())
    ax.set_ylim(L[:, 2].min(), L[:, 3].max())
    ax.set_title("start (full) and end (faded)", fontsize=10)


def law_text(law: str) -> str:
    """p(s) in plain syntax (also valid LaTeX)."""
    return "3*s^2 - 2*s^3" if law == "cubic" else "10*s^3 - 15*s^4 + 6*s^5"


def statement(params, sol=None) -> str:
    S = pair.structure(params.kinds)
    table = [r"| $i$ | joint | $\alpha_i$ | $a_i$ | $d_i$ | $\theta_i$ |", "|:-:|:-:|:-:|:-:|:-:|:-:|"]
    for i, r in enumerate(S.table.rows, start=1):
        table.append(f"| {i} | {'revolute' if r.joint == 'R' else 'prismatic'} | ${latex_pair(r.alpha)}$ | "
                     f"${latex_pair(r.a)}$ | ${latex_pair(r.d)}$ | ${latex_pair(r.theta)}$ |")
    values = ", ".join(f"${latex_pair(s)} = {v:g}$" for s, v in zip(S.params, params.values))
    u1, u2 = units_of(params.kinds)
    if params.gravity:
        where = (r"in a vertical plane (the $x_0 y_0$ plane of frame 0): gravity acts along $-\boldsymbol y_0$ with "
                 rf"$g_0 = {params.g0:g}$ m/s²")
    else:
        where = r"in a horizontal plane (the $x_0 y_0$ plane of frame 0): no gravity acts"
    qu = "rad" if params.kinds == "RR" else "(rad, m)"
    return (f"A planar {params.kinds} robot moves {where}. Its Denavit-Hartenberg table (standard convention, joint "
            f"variables $q_1, q_2$):\n\n" + "\n".join(table) + "\n\n"
            f"Links: {S.assumptions}. Values (SI units: kg, m, kg m²): {values}.\n\n"
            f"It moves rest to rest from $\\boldsymbol q_s = {row(params.q_start, 2)}$ to "
            f"$\\boldsymbol q_e = {row(params.q_end, 2)}$ {qu} along the {params.law} timing law\n\n"
            f"$$ \\boldsymbol q(s) = \\boldsymbol q_s + (\\boldsymbol q_e - \\boldsymbol q_s)\\,({law_text(params.law).replace('*', ' ')}),"
            f"\\qquad s = t/T \\in [0, 1], $$\n\n"
            f"in the nominal duration $T = {params.T:g}$ s. Its model is $\\boldsymbol M(\\boldsymbol q)\\ddot{{\\boldsymbol q}} + "
            f"\\boldsymbol c(\\boldsymbol q, \\dot{{\\boldsymbol q}}) + \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau$: "
            f"$\\tau_i$ is the torque (force, for a prismatic joint) of motor $i$, positive in the direction of "
            f"increasing $q_i$. The joint torques (forces) are bounded: "
            f"$|\\tau_1(t)| \\le \\tau_{{\\max,1}} = {params.tau_max[0]:g}$ {u1} and "
            f"$|\\tau_2(t)| \\le \\tau_{{\\max,2}} = {params.tau_max[1]:g}$ {u2}, **for every** $t \\in [0, T]$ of the "
            f"motion (continuously, not only at samples; at $t = 0$ and $t = T$ the torque is that of the motion, the "
            f"limit from inside $[0, T]$). The motion is changed only by a uniform time scaling: the same path "
            f"$\\boldsymbol q(s)$ with $s = t/T'$ for another duration $T'$.\n\n"
            f"Asked (torques in {vector_unit(params.kinds)}, times in s; give at least 4 significant digits):\n\n"
            f"1. The torque profile $\\boldsymbol\\tau(t)$ for the nominal $T$: give $\\boldsymbol\\tau(0)$, "
            f"$\\boldsymbol\\tau(T/4)$ and $\\boldsymbol\\tau(T/2)$.\n"
            f"2. The minimum duration $T^*$ of a uniform scaling at which every bound holds on all of $[0, T^*]$.\n"
            f"3. Which joint reaches its bound at $T^*$ (1 or 2), and at which instant $t^*$ of the scaled motion "
            f"(seconds from its start).\n"
            f"4. The torques $\\boldsymbol\\tau(t^*)$ of both joints there.\n")


def solution_text(params, sol, checks=()) -> str:
    sc, T = sol.scaling, params.T
    i = sc.joint + 1
    a_star, g_star = sol.a_star, sol.g_star
    sign = "+" if a_star[sc.joint] > 0 else "-"
    lines = [
        r"**Scaling.** With $s = t/T$, $\dot{\boldsymbol q} = \boldsymbol q'(s)/T$ and $\ddot{\boldsymbol q} = "
        r"\boldsymbol q''(s)/T^2$; $\boldsymbol c$ is quadratic in $\dot{\boldsymbol q}$, so $\boldsymbol c(\boldsymbol q, "
        r"\boldsymbol q'/T) = \boldsymbol c(\boldsymbol q, \boldsymbol q')/T^2$ and"
        "\n\n$$ \\boldsymbol\\tau(s; T) = \\frac{\\boldsymbol M(\\boldsymbol q)\\boldsymbol q''(s) + \\boldsymbol c(\\boldsymbol q, "
        "\\boldsymbol q'(s))}{T^2} + \\boldsymbol g(\\boldsymbol q) = \\frac{\\boldsymbol a(s)}{T^2} + \\boldsymbol g(s). $$\n",
        f"**Nominal profile** ($T = {T:g}$ s): $\\boldsymbol a(0) = {row(sol.a[0])}$, $\\boldsymbol g(0) = {row(sol.g[0])}$, so "
        f"$\\boldsymbol\\tau(0) = {row(sol.tau_nominal[0])}$; $\\boldsymbol\\tau(T/4) = {row(sol.tau_nominal[1])}$ "
        f"($\\boldsymbol a(1/4) = {row(sol.a[1])}$, $\\boldsymbol g(1/4) = {row(sol.g[1])}$); "
        f"$\\boldsymbol\\tau(T/2) = {row(sol.tau_nominal[2])}$ ($\\boldsymbol a(1/2) = {row(sol.a[2])}$, "
        f"$\\boldsymbol g(1/2) = {row(sol.g[2])}$).\n",
        r"**Bound.** Since $|g_i(s)| < \tau_{\max,i}$ everywhere on the path, $|a_i/T^2 + g_i| \le \tau_{\max,i}$ holds iff "
        r"$T \ge T_i(s) = \sqrt{|a_i(s)| / (\tau_{\max,i} - \operatorname{sign}(a_i(s))\, g_i(s))}$, a condition monotone "
        r"in $T$: the feasible durations are $T \ge T^* = \max_i \max_s T_i(s)$. On a dense grid of $s$, refined by a "
        f"bounded scalar search: $\\max_s T_1(s) = {num(sc.T_joint[0])}$ s at $s = {num(sc.s_joint[0])}$, "
        f"$\\max_s T_2(s) = {num(sc.T_joint[1])}$ s at $s = {num(sc.s_joint[1])}$.\n",
        f"**Result.** $T^* = {num(sc.T_star)}$ s (a factor $T^*/T = {num(sc.T_star / T)}$); joint {i} binds at "
        f"$s^* = {num(sc.s_star)}$, i.e. $t^* = s^* T^* = {num(sc.t_star)}$ s, where $a_{i}(s^*) = {num(a_star[sc.joint])}$ and "
        f"$g_{i} = {num(g_star[sc.joint])}$, so $\\tau_{i}(t^*) = {sign}\\tau_{{\\max,{i}}}$: "
        f"$\\boldsymbol\\tau(t^*) = {row(sc.tau_star)}$.\n",
    ]
    if checks:
        lines.append(verified_list(checks, of="the closed form"))
    return "\n".join(lines)
