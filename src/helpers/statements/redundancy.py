"""The words of family ex2 (redundancy resolution of a planar nR arm with a moving target,
``helpers.exercises.redundancy``): its title, statement, worked solution and figure.

``params`` is the family's draw (arm, joint ranges, q, the task "pointing" or "position", the target
p_t and its velocity pd_t, the gains k and beta, whether the pointing error is wrapped), ``sol`` its
solution (p, H and grad H, the task Jacobian J, the error e, the commands qd_H and qd, and for
pointing alpha, alpha_d and J_alpha_d); the formulas are those of ``control.pointing`` and
``control.position_task``.
"""
from __future__ import annotations

import numpy as np

from helpers.robots.planar import planar_arm
from helpers.statements.wording import column, matrix, num, pi_multiple, pi_row, row
from helpers.ui.drawing import planar_joint_positions


def title(params, sol=None) -> str:
    """What tells this variant apart: the task and the number of joints."""
    if params.task == "pointing":
        return f"Redundancy: a planar {params.n}R arm pointing at a moving target"
    return f"Redundancy: the end effector of a planar {params.n}R arm on a moving target"


def figure_alt(params, sol=None) -> str:
    """The figure's text alternative (read by the exam writer, and stored in answers.json)."""
    what = ("its last link pointing along alpha and the line of sight to the target" if params.task == "pointing"
            else "the error from its end effector to the target")
    return (f"The {params.n}R planar arm at q = ({', '.join(f'{x:.3f}' for x in params.q)}) rad with its joint "
            f"labels, {what}, the target at p_t = ({params.p_t[0]:g}, {params.p_t[1]:g}) m and an arrow for its "
            f"velocity ({params.pd_t[0]:g}, {params.pd_t[1]:g}) m/s.")


def _ranges_tex(params) -> str:
    """The joint ranges, two to a line (aligned), so that a 5R's fit a page's column and a phone's."""
    ranges = [f"q_{i} &\\in \\left[{pi_multiple(lo)},\\ {pi_multiple(hi)}\\right]"
              for i, (lo, hi) in enumerate(zip(params.q_min, params.q_max), start=1)]
    rows = [",\\quad & ".join(ranges[i:i + 2]) for i in range(0, len(ranges), 2)]
    return "\\begin{aligned} " + ", \\\\ ".join(rows) + " \\end{aligned}"


def statement(params, sol=None) -> str:
    n, pointing = params.n, params.task == "pointing"
    J_name = r"\boldsymbol J_r" if pointing else r"\boldsymbol J_p"
    error_name = "$e_r$ [rad]" if pointing else r"$\boldsymbol e$ [m]"
    lines = [
        f"Consider the {n}R planar robot of the figure, with link lengths "
        f"$\\boldsymbol l = {row(params.lengths, 1)}$ m and D-H joint variables $q_i$ "
        "(the end effector points along the direction $\\alpha = q_1 + \\dots + q_n$ of the last link).",
        "",
    ]
    if pointing:
        lines += [
            "The primary task is to **point the last link at a moving target** $\\boldsymbol p_t(t)$ in the plane "
            "$(x_0, y_0)$: $\\alpha$ must follow the direction $\\alpha_d = \\operatorname{atan2}(p_{ty} - p_y,\\ p_{tx} - p_x)$ "
            "of the line of sight from the end effector $\\boldsymbol p(\\boldsymbol q)$ to the target. "
            "The task Jacobian $\\boldsymbol J_r(\\boldsymbol q)$ ($1\\times n$) is the one of the task equation "
            "$\\boldsymbol J_r\\dot{\\boldsymbol q} = \\boldsymbol J_{\\alpha_d}\\dot{\\boldsymbol p}_t$, with "
            "$\\dot\\alpha_d = \\boldsymbol J_{\\alpha_d}(\\dot{\\boldsymbol p} - \\dot{\\boldsymbol p}_t)$, and the pointing error is "
            "$e_r = \\alpha_d - \\alpha$"
            + (", taken in $(-\\pi, \\pi]$." if params.wrap else " with $\\alpha_d$ from $\\operatorname{atan2} \\in (-\\pi, \\pi]$ (not wrapped)."),
        ]
    else:
        lines += [
            "The primary task is to **bring the end effector $\\boldsymbol p(\\boldsymbol q)$ onto a moving target** "
            "$\\boldsymbol p_t(t)$ in the plane $(x_0, y_0)$; the task Jacobian is $\\boldsymbol J_p(\\boldsymbol q) = "
            "\\partial\\boldsymbol p/\\partial\\boldsymbol q$ ($2\\times n$) and the task error is "
            "$\\boldsymbol e = \\boldsymbol p_t - \\boldsymbol p(\\boldsymbol q)$.",
        ]
    lines += [
        "",
        "The extra degrees of freedom keep the joints close to the middle of their ranges",
        "",
        f"$$ {_ranges_tex(params)} $$",
        "",
        "by the projected gradient of $H(\\boldsymbol q) = \\frac{1}{2n}\\sum_{i=1}^{n}\\left(\\frac{q_i - \\bar q_i}{q_{M,i} - q_{m,i}}\\right)^2$, "
        "$\\bar q_i = (q_{m,i} + q_{M,i})/2$, with step $\\beta$: the null-space term is "
        "$-(\\boldsymbol I - \\boldsymbol J^\\#\\boldsymbol J)\\,\\beta\\nabla H(\\boldsymbol q)$.",
        "",
        f"The robot is at $\\boldsymbol q = {pi_row(params.q)}$ rad; the target is at "
        f"$\\boldsymbol p_t = {row(params.p_t, 1)}$ m and moves with $\\dot{{\\boldsymbol p}}_t = {row(params.pd_t, 1)}$ m/s. "
        f"Gains: $k = {num(params.k, 1)}$ s$^{{-1}}$, $\\beta = {num(params.beta, 0)}$.",
        "",
        "Compute, at this instant (give 4 significant digits):",
        "",
        "1. the end-effector position $\\boldsymbol p(\\boldsymbol q)$ [m] and the gradient $\\nabla H(\\boldsymbol q)$;",
        f"2. the task Jacobian ${J_name}(\\boldsymbol q)$;",
        f"3. the task error {error_name};",
        "4. the joint velocity $\\dot{\\boldsymbol q}_H$ [rad/s] of the projected-gradient command that realizes the "
        "task velocity with no error feedback;",
        "5. the command $\\dot{\\boldsymbol q}$ [rad/s] with error feedback of gain $k$, so that the task error "
        "obeys $\\dot e = -k e$.",
    ]
    return "\n".join(lines) + "\n"


def solution_text(params, sol, checks=()) -> str:
    pointing = params.task == "pointing"
    lines = [
        f"**Kinematics.** $\\boldsymbol p(\\boldsymbol q) = \\sum_i l_i(\\cos(q_1 + \\dots + q_i),\\ \\sin(q_1 + \\dots + q_i)) "
        f"= {row(sol.p)}$ m, $\\boldsymbol J_p = \\partial\\boldsymbol p/\\partial\\boldsymbol q$, $H(\\boldsymbol q) = {num(sol.H)}$, "
        f"$\\nabla H(\\boldsymbol q) = \\frac1n\\left(\\frac{{q_i - \\bar q_i}}{{(q_{{M,i}} - q_{{m,i}})^2}}\\right)_i = {row(sol.grad_H)}$.",
        "",
    ]
    if pointing:
        lines += [
            f"**Task.** $\\alpha = {num(sol.alpha)}$ rad, $\\alpha_d = {num(sol.alpha_d)}$ rad, and with "
            "$r^2 = \\|\\boldsymbol p_t - \\boldsymbol p\\|^2$, "
            f"$\\boldsymbol J_{{\\alpha_d}} = (p_{{ty}} - p_y,\\ -(p_{{tx}} - p_x))/r^2 = {row(sol.J_alpha_d)}$ m$^{{-1}}$. "
            "The task equation $\\dot e_r = \\boldsymbol J_r\\dot{\\boldsymbol q} - \\boldsymbol J_{\\alpha_d}\\dot{\\boldsymbol p}_t$ has",
            "",
            f"$$ \\boldsymbol J_r = \\boldsymbol J_{{\\alpha_d}}\\boldsymbol J_p(\\boldsymbol q) - \\boldsymbol J_\\alpha = {row(sol.J)},"
            f"\\qquad e_r = \\alpha_d - \\alpha = {num(sol.e)}\\ \\text{{rad}}. $$",
            "",
            "**Commands.** With $\\boldsymbol J_r^\\# = \\boldsymbol J_r^T/(\\boldsymbol J_r\\boldsymbol J_r^T)$,",
            "",
            "$$ \\dot{\\boldsymbol q}_H = \\boldsymbol J_r^\\#\\boldsymbol J_{\\alpha_d}\\dot{\\boldsymbol p}_t - "
            "(\\boldsymbol I - \\boldsymbol J_r^\\#\\boldsymbol J_r)\\beta\\nabla H "
            f"= {row(sol.qd_H)}\\ \\text{{rad/s}}, $$",
            "",
            "$$ \\dot{\\boldsymbol q} = \\boldsymbol J_r^\\#(\\boldsymbol J_{\\alpha_d}\\dot{\\boldsymbol p}_t - k\\,e_r) - "
            "(\\boldsymbol I - \\boldsymbol J_r^\\#\\boldsymbol J_r)\\beta\\nabla H "
            f"= {row(sol.qd)}\\ \\text{{rad/s}}, $$",
            "",
            "so that $\\dot e_r = -k\\,e_r$ ($\\boldsymbol J_r\\boldsymbol J_r^\\# = 1$).",
        ]
    else:
        lines += [
            "**Task.**",
            "",
            f"$$ \\boldsymbol J_p(\\boldsymbol q) = {matrix(sol.J)},\\qquad \\boldsymbol e = \\boldsymbol p_t - \\boldsymbol p = {column(sol.e)}\\ \\text{{m}}. $$",
            "",
            "**Commands.** With $\\boldsymbol J_p^\\# = \\boldsymbol J_p^T(\\boldsymbol J_p\\boldsymbol J_p^T)^{-1}$,",
            "",
            "$$ \\dot{\\boldsymbol q}_H = \\boldsymbol J_p^\\#\\dot{\\boldsymbol p}_t - "
            "(\\boldsymbol I - \\boldsymbol J_p^\\#\\boldsymbol J_p)\\beta\\nabla H "
            f"= {row(sol.qd_H)}\\ \\text{{rad/s}}, $$",
            "",
            "$$ \\dot{\\boldsymbol q} = \\boldsymbol J_p^\\#(\\dot{\\boldsymbol p}_t + k\\,\\boldsymbol e) - "
            "(\\boldsymbol I - \\boldsymbol J_p^\\#\\boldsymbol J_p)\\beta\\nabla H "
            f"= {row(sol.qd)}\\ \\text{{rad/s}}, $$",
            "",
            "so that $\\dot{\\boldsymbol e} = \\dot{\\boldsymbol p}_t - \\boldsymbol J_p\\dot{\\boldsymbol q} = -k\\,\\boldsymbol e$ "
            "($\\boldsymbol J_p\\boldsymbol J_p^\\# = \\boldsymbol I$).",
        ]
    lines += [
        "",
        f"**Check.** In a closed-loop simulation over {params.t_final:.2f} s, with the target moving as "
        "$\\boldsymbol p_t + \\dot{\\boldsymbol p}_t t$, the task error re-measured from the arm's geometry follows "
        "$e(0)\\,e^{-kt}$.",
    ]
    return "\n".join(lines) + "\n"


def draw_figure(fig, params, sol=None) -> None:
    """The arm at q with its joint labels, the target p_t with its velocity, and (pointing) the ray and line of sight."""
    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    q, p_t, pd_t = np.array(params.q), np.array(params.p_t), np.array(params.pd_t)
    pts = planar_joint_positions(q, params.lengths)
    if params.task == "pointing":
        from helpers.exams.june2024.ex2_figures import draw_pointing_scene

        draw_pointing_scene(ax, planar_arm(params.n, params.lengths), q, p_t, ray_length=0.6 * max(params.lengths))
    else:
        draw_base(ax)
        draw_planar_arm(ax, q, params.lengths)
        ax.plot(*np.array([pts[-1], p_t]).T, color="0.35", lw=1.2, ls="--", label=r"error $e = p_t - p$")
        ax.plot([p_t[0]], [p_t[1]], marker="*", ms=16, color="#e67e22", mec="k", mew=0.6, ls="none", label="target $p_t$")
    for i, (x, y) in enumerate(pts[:-1], start=1):
        ax.annotate(f"$q_{i}$", (x, y), xytext=(8, -14), textcoords="offset points", fontsize=10)
    if np.any(pd_t):
        ax.annotate("", xy=p_t + 0.5 * pd_t, xytext=p_t, arrowprops=dict(arrowstyle="->", color="#e67e22", lw=1.8))
        ax.annotate(r"$\dot p_t$", p_t + 0.5 * pd_t, xytext=(4, 4), textcoords="offset points", fontsize=10)
    everything = np.vstack([pts, p_t, p_t + 0.5 * pd_t])
    lo, hi = everything.min(axis=0) - 0.4, everything.max(axis=0) + 0.4
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
