"""The words of family ex4 (fault detection with the generalized-momentum residual, ``helpers.exercises.fault``):
its title, statement, worked solution and figure, and the units of its forces and momenta.

``params`` is the family's draw (the robot ``kinds`` and its plane ``gravity``, the link values, the PD
controller, the residual gains k, the fault's shape, joint, size, onset and rise), ``sol`` its solution
(the model, the pieces of r_j(t) from the onset, numeric ``response`` and symbolic
``response_symbolic``); the model's short form is ``control.residual.short_terms(sol.model)``.
"""
from __future__ import annotations

import sympy as sp

from helpers.control.residual import short_terms
from helpers.robots.planar_pair import structure
from helpers.statements.planar_pair import figure_points, latex_pair
from helpers.statements.wording import verified_list


def unit_of(kind: str, what: str) -> str:
    """The unit of a force (``what="force"``) or momentum of a revolute (``kind="R"``) or prismatic joint."""
    return {"force": {"R": "N m", "P": "N"}, "momentum": {"R": "N m s", "P": "N s"}}[what][kind]


def title(params, sol=None) -> str:
    """What tells this variant apart: the robot, its plane, and the fault's shape and joint."""
    plane = "vertical plane" if params.gravity else "horizontal plane"
    return (f"Fault detection: {'an' if params.kinds[0] == 'R' else 'a'} {params.kinds} robot in a {plane}, "
            f"a {params.shape} fault on joint {params.joint + 1}")


def figure_alt(params, sol=None) -> str:
    """What the figure shows, for its alt text and caption."""
    q = ", ".join(f"{x:g} {'rad' if kind == 'R' else 'm'}" for x, kind in zip(params.q_d, params.kinds))
    drawn = {"R": "a revolute joint as a circle", "P": "a prismatic joint sliding along a grey guide"}
    joints = " and ".join(drawn[k] for k in dict.fromkeys(params.kinds))
    gravity = (f"and an arrow g_0 for gravity (along {params.gravity}), pointing down" if params.gravity
               else "in a horizontal plane (no gravity)")
    return (f"The planar {params.kinds} robot at its set point q_d = ({q}), drawn in its plane: the links in blue, {joints}, "
            f"{'joint 1 on a hatched base' if params.kinds[0] == 'R' else 'the guide of joint 1 fixed to the base'}, the centres of mass as red dots, the joint labels q_1 and q_2, "
            f"{gravity}.")


def draw_figure(fig, params, sol=None) -> None:
    """The robot at q_d in its plane (``ui.drawing.draw_two_joint_robot``), gravity pointing down."""
    from helpers.ui.drawing import draw_two_joint_robot

    pts = figure_points(params)
    ax = fig.add_subplot()
    draw_two_joint_robot(ax, params.kinds, pts["base"], pts["joint2"], pts["tip"], pts["axes"], pts["coms"], pts["gravity"])


def _displays(*quantities) -> str:
    """Displayed formulas of (lhs, entry name, matrix) on one line when they fit the text column, else each
    quantity (and, if need be, each entry) on its own (``helpers.ui.latex.displays``)."""
    from helpers.ui.latex import LINE_WIDTH, displays, tex_width

    q = (sp.Symbol("q1", real=True), sp.Symbol("q2", real=True))
    whole = ",\\qquad ".join(f"{lhs} = {latex_pair(A)}" for lhs, _, A in quantities)
    if tex_width(whole) <= LINE_WIDTH:
        return f"$$ {whole} $$\n"
    return "".join(f"$$ {tex} $$\n\n" for lhs, name, A in quantities for tex in displays(lhs, name, A, q))


def _fault_text(params) -> str:
    j, unit = params.joint + 1, unit_of(params.kinds[params.joint], "force")
    if params.shape == "step":
        return (f"a step of $a = {params.size:g}$ {unit} on joint {j} from $t_0 = {params.onset:g}$ s: "
                f"$u_{{f{j}}}(t) = a$ for $t \\ge t_0$, zero before")
    return (f"a ramp on joint {j} from $t_0 = {params.onset:g}$ s reaching $a = {params.size:g}$ {unit} after "
            f"$T = {params.rise:g}$ s: $u_{{f{j}}}(t) = a \\min\\left((t - t_0)/T, 1\\right)$ for $t \\ge t_0$, zero before")


def _start_text(params) -> str:
    if params.q0 is None:
        return "It is at rest at the set point $\\boldsymbol q_d$"
    return f"It starts at rest at $\\boldsymbol q = ({params.q0[0]:g}, {params.q0[1]:g})$"


def statement(params, sol) -> str:
    S = structure(params.kinds)
    table = [r"| $i$ | joint | $\alpha_i$ | $a_i$ | $d_i$ | $\theta_i$ |", "|:-:|:-:|:-:|:-:|:-:|:-:|"]
    for i, row in enumerate(S.table.rows, start=1):
        table.append(f"| {i} | {'revolute' if row.joint == 'R' else 'prismatic'} | ${sp.latex(row.alpha)}$ | "
                     f"${latex_pair(row.a)}$ | ${latex_pair(row.d)}$ | ${latex_pair(row.theta)}$ |")
    plane = "xy" if S.plane == (0, 1) else "xz"
    if params.gravity:
        where = (f"in a vertical plane (the ${plane[0]}_0 {plane[1]}_0$ plane of frame 0): gravity acts along "
                 f"${params.gravity[0]}\\boldsymbol {params.gravity[1]}_0$ with acceleration $g_0$")
    else:
        where = f"in a horizontal plane (the ${plane[0]}_0 {plane[1]}_0$ plane of frame 0): no gravity acts"
    j = params.joint + 1
    diag = lambda v: r"\mathrm{diag}(" + ", ".join(f"{x:g}" for x in v) + ")"  # noqa: E731
    asked = [r"Derive the model $\boldsymbol M(\boldsymbol q)\ddot{\boldsymbol q} + \boldsymbol c(\boldsymbol q, \dot{\boldsymbol q}) "
             r"+ \boldsymbol g(\boldsymbol q) = \boldsymbol u - \boldsymbol u_f$: give $\boldsymbol M$, $\boldsymbol c$ and $\boldsymbol g$.",
             r"Give the generalized momentum $\boldsymbol p = \boldsymbol M(\boldsymbol q)\dot{\boldsymbol q}$ and the terms "
             r"$\alpha_i$ of $\dot{\boldsymbol p} = \boldsymbol u - \boldsymbol u_f - \boldsymbol\alpha(\boldsymbol q, \dot{\boldsymbol q})$.",
             (f"Give the time response $r_{{{j}}}(t)$ of the residual of joint {j} "
              + ("for $t \\ge t_0$" if params.shape == "step" else "for $t_0 \\le t \\le t_0 + T$")
              + " (with the numbers above, $t$ in seconds) and its steady-state value (give 4 significant digits)."),
             "Which residuals respond to this fault (1 for a residual that departs from zero, 0 for one that stays at zero)?"]
    return (f"A planar {params.kinds} robot moves {where}. Its Denavit-Hartenberg table (standard convention, joint "
            f"variables $q_1, q_2$):\n\n" + "\n".join(table) + "\n\n"
            f"Links: {S.assumptions}.\n\n"
            f"{_start_text(params)} under PD control with gravity compensation "
            f"$\\boldsymbol u = K_P(\\boldsymbol q_d - \\boldsymbol q) - K_D\\dot{{\\boldsymbol q}} + \\boldsymbol g(\\boldsymbol q)$, "
            f"$K_P = {diag(params.Kp)}$, $K_D = {diag(params.Kd)}$, $\\boldsymbol q_d = ({params.q_d[0]:g}, {params.q_d[1]:g})$. "
            f"An actuator fault appears: {_fault_text(params)}. It is detected with the momentum residual\n\n"
            r"$$ \boldsymbol r(t) = K\left(\int_0^t \left(\boldsymbol u - \boldsymbol\alpha(\boldsymbol q, \dot{\boldsymbol q}) - "
            r"\boldsymbol r\right)d\tau - \left(\boldsymbol p(t) - \boldsymbol p(0)\right)\right),\qquad "
            f"K = {diag(params.k)} $$\n\nAsked:\n\n" + "\n".join(f"{n}. {item}" for n, item in enumerate(asked, start=1)) + "\n")


def solution_text(params, sol, checks=()) -> str:
    j, short = params.joint + 1, short_terms(sol.model)
    M, c, g, p, al = (short[name] for name in ("M", "c", "g", "p", "alpha"))
    k_symbol = sp.Symbol("k", positive=True)  # as in residual_response, shown as k_j
    shown = sol.response_symbolic[0][2].xreplace({k_symbol: sp.Symbol(f"k_{j}", positive=True)})
    lines = ["**Model** (moving frames for $T$, $U = -\\sum_i m_i\\boldsymbol g_0^T\\boldsymbol p_{ci}$, "
             "$\\boldsymbol c$ from the Christoffel symbols):\n\n"
             + _displays(("\\boldsymbol M(\\boldsymbol q)", "M", M), ("\\boldsymbol c", "c", c), ("\\boldsymbol g", "g", g)),
             "**Momentum.** $\\dot{\\boldsymbol p} = \\boldsymbol M\\ddot{\\boldsymbol q} + \\dot{\\boldsymbol M}\\dot{\\boldsymbol q}$ "
             "and $\\dot{\\boldsymbol M}\\dot{\\boldsymbol q} - \\boldsymbol c = \\left(\\tfrac12\\dot{\\boldsymbol q}^T"
             "(\\partial\\boldsymbol M/\\partial q_i)\\dot{\\boldsymbol q}\\right)_i$, so that "
             "$\\alpha_i = -\\tfrac12\\dot{\\boldsymbol q}^T(\\partial\\boldsymbol M/\\partial q_i)\\dot{\\boldsymbol q} + g_i$:\n\n"
             + _displays(("\\boldsymbol p", "p", p), ("\\boldsymbol\\alpha", "\\alpha", al)),
             f"**Residual.** Differentiating, $\\dot{{\\boldsymbol r}} = K(\\boldsymbol u - \\boldsymbol\\alpha - \\boldsymbol r - "
             f"\\dot{{\\boldsymbol p}}) = K(\\boldsymbol u_f - \\boldsymbol r)$: each $r_i$ is $u_{{fi}}$ through a first-order filter "
             f"of time constant $1/k_i$. With the fault on joint {j} only, $r_{{{j}}}$ responds and $r_{{{3 - j}}}$ stays at zero "
             f"(responds: {tuple(1 if i == params.joint else 0 for i in range(2))}). From "
             f"$r_{{{j}}}(t) = k_{{{j}}}\\int_{{t_0}}^t e^{{-k_{{{j}}}(t - s)}}u_{{f{j}}}(s)\\,ds$:\n\n"
             f"$$ r_{{{j}}}(t) = {sp.latex(shown)} "
             + (r"\quad (t \ge t_0)" if params.shape == "step" else r"\quad (t_0 \le t \le t_0 + T)") + " $$\n\n"
             f"and with $a = {params.size:g}$, $k_{{{j}}} = {params.k[params.joint]:g}$, $t_0 = {params.onset:g}$"
             + (f", $T = {params.rise:g}$" if params.shape == "ramp" else "")
             + f": $r_{{{j}}}(t) = {sp.latex(sol.response[0][2])}$. "
             f"The steady state is $r_{{{j}}}(\\infty) = a = {params.size:g}$ "
             f"{unit_of(params.kinds[params.joint], 'force')}.\n"]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)
