"""The words of family ex7 (redundancy resolution with two tasks in order of priority,
``helpers.exercises.task_priority``): its title, statement, worked solution and figure, and how a
residual of rounding noise is printed (``snap``, which the family's answers use too).

``params`` is the family's draw (arm, q, the secondary task "point" of DH frame ``frame`` or
"orientation", the references p_d, pd_d and x2_d, the gain k), ``sol`` its solution (p, x2, the
Jacobians J1 and J2, the errors and task velocities, the library's ``TaskPriority`` result, and the
horizon and damping of the closed loop that the family checks); the formulas are those of
``control.task_priority``.
"""
from __future__ import annotations

import numpy as np

from helpers.control import task_priority as tp
from helpers.statements.wording import column, matrix, num, pi_multiple, pi_row, row
from helpers.ui.drawing import planar_joint_positions


def snap(v) -> np.ndarray:
    """Rounding noise (|x| < 1e-9) snapped to zero, so that a zero residual is printed and stored as 0."""
    v = np.array(v, dtype=float)
    v[np.abs(v) < 1e-9] = 0.0
    return v + 0.0


def secondary_name(params) -> str:
    """What the secondary task is, in words (the title and the statement)."""
    if params.secondary == "orientation":
        return "the end-effector orientation"
    return f"the position of joint {params.frame + 1}"


def title(params, sol=None) -> str:
    return f"Task priority, {params.n}R arm: the end-effector position, then {secondary_name(params)}"


def figure_alt(params, sol=None) -> str:
    q = ", ".join(f"{x:.3f}" for x in params.q)
    second = (f"the point of joint {params.frame + 1} marked with a square and its target x_2d = "
              f"({params.x2_d[0]:g}, {params.x2_d[1]:g}) m with a diamond" if params.secondary == "point" else
              f"a dashed ray from the end effector at the target orientation alpha_d = {params.x2_d[0]:.3f} rad")
    return (f"The {params.n}R planar arm at q = ({q}) rad with its joint labels, the end-effector reference "
            f"p_d = ({params.p_d[0]:g}, {params.p_d[1]:g}) m as a star with an arrow for its velocity "
            f"({params.pd_d[0]:g}, {params.pd_d[1]:g}) m/s, and {second}.")


def statement(params, sol=None) -> str:
    n, point = params.n, params.secondary == "point"
    j = params.frame
    lines = [
        f"Consider the {n}R planar robot of the figure, with link lengths $\\boldsymbol l = {row(params.lengths, 1)}$ m "
        "and D-H joint variables $q_i$ (link $i$ makes the angle $q_1 + \\dots + q_i$ with $x_0$). "
        f"The robot is at $\\boldsymbol q = {pi_row(params.q)}$ rad. All vectors are in the base frame $(x_0, y_0)$.",
        "",
        "**Primary task** (higher priority): the end-effector position $\\boldsymbol x_1 = \\boldsymbol p(\\boldsymbol q)$ "
        "tracks the reference $\\boldsymbol p_d(t)$, which is at "
        f"$\\boldsymbol p_d = {row(params.p_d, 1)}$ m at this instant and moves with $\\dot{{\\boldsymbol p}}_d = {row(params.pd_d, 1)}$ m/s. "
        "The commanded task velocity is $\\dot{\\boldsymbol x}_1 = \\dot{\\boldsymbol p}_d + k\\,(\\boldsymbol p_d - \\boldsymbol p(\\boldsymbol q))$.",
        "",
    ]
    if point:
        lines.append(
            f"**Secondary task** (lower priority): the position $\\boldsymbol x_2 = \\boldsymbol p_{j}(\\boldsymbol q)$ of the origin "
            f"of D-H frame {j}, the centre of joint {j + 1} (the end of link {j}), goes to the fixed target "
            f"$\\boldsymbol x_{{2d}} = {row(params.x2_d, 1)}$ m, with the commanded velocity "
            "$\\dot{\\boldsymbol x}_2 = k\\,(\\boldsymbol x_{2d} - \\boldsymbol x_2(\\boldsymbol q))$ ($m_2 = 2$).")
    else:
        lines.append(
            "**Secondary task** (lower priority): the orientation $x_2 = \\alpha(\\boldsymbol q) = q_1 + \\dots + q_n$ of the "
            f"last link (from $x_0$, counterclockwise, not wrapped) goes to the fixed target $\\alpha_d = {pi_multiple(params.x2_d[0])}$ rad, "
            "with the commanded velocity $\\dot x_2 = k\\,(\\alpha_d - \\alpha(\\boldsymbol q))$ ($m_2 = 1$).")
    lines += [
        "",
        f"The gain is $k = {num(params.k, 0)}$ s$^{{-1}}$. The joint velocity is chosen by the task-priority formula",
        "",
        "$$ \\dot{\\boldsymbol q} = \\boldsymbol J_1^\\#\\dot{\\boldsymbol x}_1 + (\\boldsymbol J_2\\boldsymbol P_1)^\\#"
        "(\\dot{\\boldsymbol x}_2 - \\boldsymbol J_2\\boldsymbol J_1^\\#\\dot{\\boldsymbol x}_1),\\qquad "
        "\\boldsymbol P_1 = \\boldsymbol I - \\boldsymbol J_1^\\#\\boldsymbol J_1, $$",
        "",
        "with $^\\#$ the Moore-Penrose pseudoinverse (of a rank-deficient matrix it inverts only the non-zero singular values) "
        "and $\\boldsymbol J_i = \\partial\\boldsymbol x_i/\\partial\\boldsymbol q$.",
        "",
        "Compute, at this instant (numbers to at least 4 significant digits):",
        "",
        f"1. the Jacobians $\\boldsymbol J_1(\\boldsymbol q)$ ($2\\times {n}$) and $\\boldsymbol J_2(\\boldsymbol q)$ "
        f"(${params.m2}\\times {n}$);",
        f"2. the commanded task velocities $\\dot{{\\boldsymbol x}}_1$ [m/s] and $\\dot{{\\boldsymbol x}}_2$ [{'m/s' if point else 'rad/s'}];",
        "3. the joint velocity $\\dot{\\boldsymbol q}$ [rad/s];",
        "4. the secondary task's residual error $\\boldsymbol r_2 = \\dot{\\boldsymbol x}_2 - \\boldsymbol J_2\\dot{\\boldsymbol q}$ "
        "and its Euclidean norm $\\|\\boldsymbol r_2\\|_2$;",
        "5. the rank of $\\boldsymbol J_2\\boldsymbol P_1$, and whether $\\boldsymbol q$ is an **algorithmic singularity** "
        "($\\boldsymbol J_1$ and $\\boldsymbol J_2$ of full row rank, but $\\operatorname{rank}(\\boldsymbol J_2\\boldsymbol P_1) "
        "< \\min(m_2,\\ n - 2)$): answer 1 if it is, 0 if it is not. This definition, and not the rank of the stacked "
        "Jacobian $(\\boldsymbol J_1; \\boldsymbol J_2)$ below $m_1 + m_2$, is the one asked: when $m_1 + m_2 > n$ the stacked "
        "Jacobian is never of rank $m_1 + m_2$, while $\\boldsymbol J_2\\boldsymbol P_1$ still tells whether the secondary task "
        "keeps every direction the null space of $\\boldsymbol J_1$ leaves it.",
    ]
    return "\n".join(lines) + "\n"


def solution_text(params, sol, checks=()) -> str:
    n, point, r = params.n, params.secondary == "point", sol.result
    J1_pinv = tp.pinv(sol.J1)
    J2P1_pinv = tp.pinv(r.J2P1)
    y = sol.xd2 - sol.J2 @ r.qd_1
    lines = [
        "**Kinematics.** $\\boldsymbol p(\\boldsymbol q) = \\sum_{i=1}^{n} l_i(\\cos(q_1 + \\dots + q_i),\\ \\sin(q_1 + \\dots + q_i)) "
        f"= {row(sol.p)}$ m"
        + (f", $\\boldsymbol p_{params.frame}(\\boldsymbol q) = \\sum_{{i=1}}^{{{params.frame}}} l_i(\\cos(\\dots), \\sin(\\dots)) = {row(sol.x2)}$ m."
           if point else f", $\\alpha = {num(sol.x2[0])}$ rad."),
        "",
        f"$$ \\boldsymbol J_1 = {matrix(sol.J1)},\\qquad \\boldsymbol J_2 = {matrix(sol.J2)}. $$",
        "",
        ("The columns of $\\boldsymbol J_2$ after joint " + str(params.frame) + " are zero: those joints do not move the point."
         if point else "$\\boldsymbol J_2 = (1, \\dots, 1)$: every joint turns the last link."),
        "",
        f"**Task velocities.** $\\boldsymbol e_1 = \\boldsymbol p_d - \\boldsymbol p = {column(sol.e1)}$ m, "
        f"$\\dot{{\\boldsymbol x}}_1 = \\dot{{\\boldsymbol p}}_d + k\\,\\boldsymbol e_1 = {column(sol.xd1)}$ m/s; "
        + (f"$\\dot{{\\boldsymbol x}}_2 = k\\,(\\boldsymbol x_{{2d}} - \\boldsymbol p_{params.frame}) = {column(sol.xd2)}$ m/s."
           if point else f"$\\dot x_2 = k\\,(\\alpha_d - \\alpha) = {num(sol.xd2[0])}$ rad/s."),
        "",
        "**Primary solution and projector.**",
        "",
        f"$$ \\boldsymbol J_1^\\# = \\boldsymbol J_1^T(\\boldsymbol J_1\\boldsymbol J_1^T)^{{-1}} = {matrix(J1_pinv)},\\qquad "
        f"\\boldsymbol J_1^\\#\\dot{{\\boldsymbol x}}_1 = {column(r.qd_1)}, $$",
        "",
        f"$$ \\boldsymbol J_2\\boldsymbol P_1 = \\boldsymbol J_2(\\boldsymbol I - \\boldsymbol J_1^\\#\\boldsymbol J_1) = {matrix(r.J2P1)}, $$",
        "",
        f"with singular values ${row(r.sigma)}$: rank {r.rank}, against $\\min(m_2, n - 2) = {r.full_rank}$. "
        + ("**The configuration is an algorithmic singularity**: "
           + ("the chain from the base to the wrist is stretched ($q_2 = \\dots = q_{n-1} = 0$ or $\\pi$), so with the end effector "
              "held the last link cannot turn." if not point else
              f"the two links after the point are aligned ($q_{n} = 0$ or $\\pi$), so with the end effector held the point cannot "
              "move along them.")
           + " Its pseudoinverse inverts only the non-zero singular values."
           if r.singular else "The configuration is not an algorithmic singularity."
           + (" There are more secondary components ($m_2 = 2$) than null-space directions ($n - 2 = 1$), so the secondary task "
              "cannot be realized in full." if point and n == 3 else "")),
        "",
        "**Task-priority solution.**",
        "",
        f"$$ \\dot{{\\boldsymbol x}}_2 - \\boldsymbol J_2\\boldsymbol J_1^\\#\\dot{{\\boldsymbol x}}_1 = {column(y)},\\qquad "
        f"(\\boldsymbol J_2\\boldsymbol P_1)^\\# = {matrix(J2P1_pinv)}, $$",
        "",
        f"$$ \\dot{{\\boldsymbol q}} = \\boldsymbol J_1^\\#\\dot{{\\boldsymbol x}}_1 + (\\boldsymbol J_2\\boldsymbol P_1)^\\#"
        f"(\\dot{{\\boldsymbol x}}_2 - \\boldsymbol J_2\\boldsymbol J_1^\\#\\dot{{\\boldsymbol x}}_1) = {column(r.qd)}\\ \\text{{rad/s}}. $$",
        "",
        f"**Residual.** $\\boldsymbol r_2 = \\dot{{\\boldsymbol x}}_2 - \\boldsymbol J_2\\dot{{\\boldsymbol q}} = {column(snap(r.residual))}$, "
        f"$\\|\\boldsymbol r_2\\|_2 = {num(np.linalg.norm(snap(r.residual)))}$ {'m/s' if point else 'rad/s'}: the smallest secondary "
        "error of all the joint velocities that realize the primary task ($\\boldsymbol J_1\\dot{\\boldsymbol q} = \\dot{\\boldsymbol x}_1$).",
        "",
        "**Check.** $\\boldsymbol J_1\\dot{\\boldsymbol q} = \\dot{\\boldsymbol x}_1$ (the second term lies in the null space of "
        "$\\boldsymbol J_1$); a least-squares solution over a basis of that null space gives the same $\\dot{\\boldsymbol q}$ and "
        f"residual. In a closed-loop simulation over {sol.t_final:g} s the primary error follows $\\boldsymbol e_1(0)\\,e^{{-kt}}$; "
        f"the simulated law is this one with the inverse of $\\boldsymbol J_2\\boldsymbol P_1$ damped "
        f"($\\boldsymbol A^T(\\boldsymbol A\\boldsymbol A^T + \\lambda^2\\boldsymbol I)^{{-1}}$, $\\lambda = {sol.sim_damping:g}$), so that "
        "the run stays bounded where it passes near an algorithmic singularity: the damping changes only the secondary term, "
        "which lies in the null space of $\\boldsymbol J_1$, so the primary error is the statement law's.",
    ]
    return "\n".join(lines) + "\n"


def draw_figure(fig, params, sol=None) -> None:
    """The arm at q with joint labels, the primary reference p_d and its velocity, the secondary target."""
    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    q = np.array(params.q)
    pts = planar_joint_positions(q, params.lengths)
    p_d, pd_d = np.array(params.p_d), np.array(params.pd_d)
    draw_base(ax)
    draw_planar_arm(ax, q, params.lengths, label_joints=True)
    ax.plot(*np.array([pts[-1], p_d]).T, color="0.35", lw=1.2, ls="--")
    ax.plot([p_d[0]], [p_d[1]], marker="*", ms=15, color="#e67e22", mec="k", mew=0.6, ls="none",
            label=r"primary: $p_d$")
    if np.any(pd_d):
        ax.annotate("", xy=p_d + pd_d, xytext=p_d, arrowprops=dict(arrowstyle="->", color="#e67e22", lw=1.8))
        ax.annotate(r"$\dot p_d$", p_d + pd_d, xytext=(4, 4), textcoords="offset points", fontsize=10)
    extra = [p_d, p_d + pd_d]
    if params.secondary == "point":
        x2, x2_d = pts[params.frame], np.array(params.x2_d)
        ax.plot([x2[0]], [x2[1]], marker="s", ms=10, mfc="none", mec="#7d3c98", mew=2, ls="none",
                label=f"secondary: joint {params.frame + 1}")
        ax.plot(*np.array([x2, x2_d]).T, color="#7d3c98", lw=1.0, ls=":")
        ax.plot([x2_d[0]], [x2_d[1]], marker="D", ms=9, color="#7d3c98", mec="k", mew=0.6, ls="none",
                label=r"target $x_{2d}$")
        extra.append(x2_d)
    else:
        reach = 0.8 * max(params.lengths)
        end = pts[-1] + reach * np.array([np.cos(params.x2_d[0]), np.sin(params.x2_d[0])])
        ax.plot(*np.array([pts[-1], end]).T, color="#7d3c98", lw=1.6, ls="--", label=r"secondary: $\alpha_d$")
        extra.append(end)
    everything = np.vstack([pts, *extra])
    lo, hi = everything.min(axis=0) - 0.4, everything.max(axis=0) + 0.4
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
