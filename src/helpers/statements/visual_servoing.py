"""The words of family ex15 (image-based visual servoing of point features, ``helpers.exercises.visual_servoing``):
its title, statement, worked solution and figure, and the names of the depth estimates.

``params`` is one of the family's two draws: a free camera (intrinsics, current and desired pixels, the
depths now and at the goal, lambda, the point and the rank asked, the estimate ``Lhat``) or a camera on a
planar arm (intrinsics, link lengths, height, q, q_d, the world points, lambda, the point asked), told
apart by ``on_arm``; ``sol`` its solution (the point's features and interaction matrix, the rank, the
true-depth step of ``control.visual_servoing`` and, for the free camera, the estimated-depth step). The
camera geometry is ``robots.camera``'s.
"""
from __future__ import annotations

import numpy as np

from helpers.control import visual_servoing as vs
from helpers.robots import camera as cam
from helpers.statements.wording import matrix, num, row, vector, verified_list

# the estimates Lhat of question 5, by the key the family draws (its draw chooses among these keys)
ESTIMATES = {"current_goal_Z": r"\hat{\boldsymbol L} = \boldsymbol L(\boldsymbol s, \boldsymbol Z_d)",
             "desired": r"\hat{\boldsymbol L} = \boldsymbol L(\boldsymbol s_d, \boldsymbol Z_d)"}
ESTIMATE_TEXT = {"current_goal_Z": "L(s, Z_d)", "desired": "L(s_d, Z_d)"}


def on_arm(params) -> bool:
    """A camera on a planar arm (the family's ``ArmParams``: lengths, q, q_d, world points), not a free camera."""
    return hasattr(params, "q_d")


def title(params, sol=None) -> str:
    if on_arm(params):
        pts = "one point" if params.N == 1 else f"{params.N} points"
        return f"Visual servoing with a camera on a planar {params.arm.n}R arm ({pts}, λ = {params.lam:g})"
    return f"Visual servoing of {params.N} points, free camera, goal depths in {ESTIMATE_TEXT[params.estimate]} (λ = {params.lam:g})"


def _intrinsics_text(params) -> str:
    f_x, f_y, u0, v0 = params.intrinsics
    return (f"focal lengths $f_x = {f_x:g}$ px, $f_y = {f_y:g}$ px and principal point $(u_0, v_0) = ({u0:g}, {v0:g})$ px "
            f"(a ${2 * u0:g} \\times {2 * v0:g}$ px image)")


PROJECTION = (r"A point $\boldsymbol P = (X, Y, Z)$ of the camera frame ($\boldsymbol z_c$ the optical axis, into the scene) has the "
              r"**normalized** coordinates $x = X/Z$, $y = Y/Z$ and the pixels $u = u_0 + f_x x$, $v = v_0 + f_y y$. The features "
              r"are the normalized coordinates, stacked $\boldsymbol s = (x_1, y_1, \dots, x_N, y_N)$. The points are fixed in the "
              r"world and the camera moves with $\boldsymbol v_c = (\boldsymbol v, \boldsymbol\omega)$, its linear and angular "
              r"velocity **expressed in the camera frame** ($\boldsymbol v$ in m/s, $\boldsymbol\omega$ in rad/s); "
              r"$\dot{\boldsymbol s} = \boldsymbol L\boldsymbol v_c$, $\boldsymbol L$ stacking the $2\times 6$ interaction matrices "
              r"$\boldsymbol L_i$ of the points (columns ordered $v_x, v_y, v_z, \omega_x, \omega_y, \omega_z$).")


def statement(params, sol) -> str:
    return _statement_arm(params) if on_arm(params) else _statement_camera(params)


def _statement_camera(params) -> str:
    k = params.point + 1
    table = ["| point | current $(u, v)$ [px] | current $Z$ [m] | desired $(u, v)$ [px] | $Z_d$ at the goal [m] |",
             "|---|---|---|---|---|"]
    for i in range(params.N):
        (u, v), (ud, vd) = params.pixels[i], params.goal_pixels[i]
        table.append(f"| {i + 1} | ({u:.1f}, {v:.1f}) | {params.depths[i]:.2f} | ({ud:.2f}, {vd:.2f}) | "
                     f"{params.goal_depths[i]:.3f} |")
    rank_of = "of all the points" if params.rank_points == params.N else "of points 1 and 2 only"
    est = ("the current features with the goal's depths" if params.estimate == "current_goal_Z"
           else "the interaction matrix at the goal, computed once")
    lines = [
        f"A pinhole camera with {_intrinsics_text(params)} sees {params.N} points. {PROJECTION}",
        "",
        "The current image, the depths of the points now, the desired image and the depths the points have when the "
        "camera is at the goal:",
        "",
        *table,
        "",
        "The image-based law is $\\boldsymbol v_c = -\\lambda\\hat{\\boldsymbol L}^{+}\\boldsymbol e$ with the error "
        "$\\boldsymbol e = \\boldsymbol s - \\boldsymbol s_d$ **in normalized coordinates**, "
        f"$\\lambda = {params.lam:g}$ 1/s, and $\\hat{{\\boldsymbol L}}^{{+}}$ the Moore-Penrose pseudoinverse of the estimate "
        "$\\hat{\\boldsymbol L}$ (for a $2N \\times 6$ matrix of rank 6, $(\\hat{\\boldsymbol L}^T\\hat{\\boldsymbol L})^{-1}"
        "\\hat{\\boldsymbol L}^T$).",
        "",
        "Asked, at this instant (give 4 significant digits):",
        "",
        f"1. the normalized coordinates $(x_{k}, y_{k})$ of point {k} in the current image;",
        f"2. its interaction matrix $\\boldsymbol L_{k}$ ($2\\times 6$, row by row) at the current image, with its true depth "
        f"$Z_{k}$;",
        f"3. the rank of the stacked $\\boldsymbol L$ {rank_of}, at the current image with the true depths;",
        "4. the camera velocity $\\boldsymbol v_c$ of the law with the true depths, "
        "$\\hat{\\boldsymbol L} = \\boldsymbol L(\\boldsymbol s, \\boldsymbol Z)$ ($\\boldsymbol v$ in m/s, "
        "$\\boldsymbol\\omega$ in rad/s, camera frame);",
        f"5. the camera velocity $\\boldsymbol v_c$ when the depths are taken at the goal: ${ESTIMATES[params.estimate]}$, "
        f"{est}.",
        "",
        "(The figure shows the current image, circles, and the desired one, crosses.)",
    ]
    return "\n".join(lines) + "\n"


def _statement_arm(params) -> str:
    n, k = params.arm.n, params.point + 1
    lengths = ", ".join(f"l_{i + 1} = {l:g}" for i, l in enumerate(params.lengths))
    table = ["| point | $X_w$ [m] | $Y_w$ [m] | $Z_w$ [m] |", "|---|---|---|---|"]
    for i, (X, Y, Zw) in enumerate(params.points):
        table.append(f"| {i + 1} | {X:.3f} | {Y:.3f} | {Zw:.2f} |")
    phi = " + ".join(f"q_{i + 1}" for i in range(n))
    lines = [
        f"A planar {n}R arm with ${lengths}$ m (relative joint angles, joint axes along $\\boldsymbol z_w$) carries at its tip a "
        f"camera that moves in the horizontal plane $z_w = h = {params.height:g}$ m and **looks down**: its optical axis is "
        "$\\boldsymbol z_c = -\\boldsymbol z_w$, $\\boldsymbol x_c$ is along the last link and $\\boldsymbol y_c = "
        "\\boldsymbol z_c\\times\\boldsymbol x_c$. With $\\phi = " + phi + "$, the camera's pose in the world frame is",
        "",
        r"$$ \boldsymbol p(\boldsymbol q) = \Big(\sum_i l_i\cos(q_1 + \dots + q_i),\ \sum_i l_i\sin(q_1 + \dots + q_i),\ h\Big),\quad "
        r"{}^w\boldsymbol R_c = \begin{pmatrix} \cos\phi & \sin\phi & 0 \\ \sin\phi & -\cos\phi & 0 \\ 0 & 0 & -1 \end{pmatrix}, $$",
        "",
        "and a world point $\\boldsymbol P_w$ has the camera coordinates $\\boldsymbol P = {}^w\\boldsymbol R_c^T(\\boldsymbol P_w - "
        f"\\boldsymbol p)$. {PROJECTION} The camera has {_intrinsics_text(params)}.",
        "",
        f"The arm sees {'one point' if params.N == 1 else f'{params.N} points'} fixed in the world:",
        "",
        *table,
        "",
        f"The desired image $\\boldsymbol s_d$ is the one the camera sees at $\\boldsymbol q_d = {row(params.q_d, 3)}$ rad. The law is "
        "$\\dot{\\boldsymbol q} = -\\lambda(\\boldsymbol L\\,{}^c\\!\\boldsymbol J(\\boldsymbol q))^{+}\\boldsymbol e$ with "
        "$\\boldsymbol e = \\boldsymbol s - \\boldsymbol s_d$ in normalized coordinates, the true depths in $\\boldsymbol L$, "
        f"$\\lambda = {params.lam:g}$ 1/s, ${{}}^c\\!\\boldsymbol J(\\boldsymbol q)$ the $6\\times{n}$ Jacobian that gives the "
        "camera velocity in the camera frame, $\\boldsymbol v_c = {}^c\\!\\boldsymbol J\\dot{\\boldsymbol q}$, and $^{+}$ the "
        "Moore-Penrose pseudoinverse.",
        "",
        f"Asked, at $\\boldsymbol q = {row(params.q, 3)}$ rad (give 4 significant digits):",
        "",
        f"1. the normalized coordinates $(x_{k}, y_{k})$ of point {k};",
        f"2. its interaction matrix $\\boldsymbol L_{k}$ ($2\\times 6$, row by row);",
        f"3. the rank of $\\boldsymbol L\\,{{}}^c\\!\\boldsymbol J(\\boldsymbol q)$ (a ${2 * params.N}\\times{n}$ matrix);",
        "4. the joint velocity $\\dot{\\boldsymbol q}$ [rad/s] of the law;",
        "5. the camera velocity $\\boldsymbol v_c = {}^c\\!\\boldsymbol J\\dot{\\boldsymbol q}$ it gives ($\\boldsymbol v$ in m/s, "
        "$\\boldsymbol\\omega$ in rad/s, camera frame).",
        "",
        "(The figure shows the arm from above at $\\boldsymbol q$, solid, and at $\\boldsymbol q_d$, faded, and the camera's image "
        "at both.)",
    ]
    return "\n".join(lines) + "\n"


L_FORMULA = (r"$$ \boldsymbol L_i = \begin{pmatrix} -1/Z & 0 & x/Z & xy & -(1 + x^2) & y \\ 0 & -1/Z & y/Z & 1 + y^2 & -xy & -x "
             r"\end{pmatrix} $$")


def solution_text(params, sol, checks=()) -> str:
    k = params.point + 1
    step = sol.step
    lines = [
        "**Derivation of $\\boldsymbol L$.** For a point fixed in the world, $\\dot{\\boldsymbol P} = -\\boldsymbol v - "
        "\\boldsymbol\\omega\\times\\boldsymbol P$; differentiating $x = X/Z$ gives $\\dot x = (\\dot X - x\\dot Z)/Z$, and the "
        "same for $y$, so that",
        "",
        L_FORMULA,
        "",
    ]
    if on_arm(params):
        x, y = sol.features
        lines += [
            f"**1.** At $\\boldsymbol q$, ${{}}^w\\boldsymbol R_c = {matrix(params.arm.pose(params.q).R)}$, "
            f"$\\boldsymbol p = {row(params.arm.pose(params.q).p)}$ m; the points' depths are $Z = h - Z_w = {row(step.Z)}$ m "
            f"and $\\boldsymbol s = {vector(step.s, 5)}$, so $(x_{k}, y_{k}) = {row(sol.features, 5)}$. At $\\boldsymbol q_d$, "
            f"$\\boldsymbol s_d = {vector(step.s_d, 5)}$ and $\\boldsymbol e = {vector(step.e, 5)}$.",
            "",
            f"**2.** $\\boldsymbol L_{k} = {matrix(sol.L_point)}$.",
            "",
            "**3.** With $\\boldsymbol v = {}^w\\boldsymbol R_c^T\\dot{\\boldsymbol p}$ and $\\boldsymbol\\omega = (0, 0, -\\dot\\phi)$ "
            f"(the optical axis points down), ${{}}^c\\!\\boldsymbol J = {matrix(step.cJ)}$, and "
            f"$\\boldsymbol L\\,{{}}^c\\!\\boldsymbol J = {matrix(step.LJ)}$ has rank **{sol.rank}**.",
            "",
            f"**4.** $\\dot{{\\boldsymbol q}} = -\\lambda(\\boldsymbol L\\,{{}}^c\\!\\boldsymbol J)^{{+}}\\boldsymbol e = "
            f"{row(step.qd)}$ rad/s.",
            "",
            f"**5.** $\\boldsymbol v_c = {{}}^c\\!\\boldsymbol J\\dot{{\\boldsymbol q}} = {row(step.v_c)}$ (m/s, rad/s, camera frame): "
            "only $v_x$, $v_y$ and $\\omega_z$ can be nonzero.",
            "",
        ]
    else:
        est = sol.step_est
        x, y = sol.features
        u, v = params.pixels[params.point]
        f_x, f_y, u0, v0 = params.intrinsics
        lines += [
            f"**1.** $x_{k} = (u - u_0)/f_x = ({u:g} - {u0:g})/{f_x:g} = {num(x, 5)}$, $y_{k} = (v - v_0)/f_y = "
            f"({v:g} - {v0:g})/{f_y:g} = {num(y, 5)}$. All the features: $\\boldsymbol s = {vector(step.s, 5)}$, "
            f"$\\boldsymbol s_d = {vector(step.s_d, 5)}$, $\\boldsymbol e = {vector(step.e, 5)}$.",
            "",
            f"**2.** With $Z_{k} = {params.depths[params.point]:g}$ m: $\\boldsymbol L_{k} = {matrix(sol.L_point)}$.",
            "",
            f"**3.** Each point gives two rows; {params.rank_points} points in general position give rank "
            f"**{sol.rank}** (three points or more: rank 6, unless they are collinear or the camera is on the singular cylinder).",
            "",
            "**4.** $\\boldsymbol L = \\boldsymbol L(\\boldsymbol s, \\boldsymbol Z)$ stacks the points' matrices; "
            f"$\\boldsymbol v_c = -\\lambda\\boldsymbol L^{{+}}\\boldsymbol e = {row(step.v_c)}$ (m/s, rad/s, camera frame)."
            + (" With 3 points $\\boldsymbol L$ is square and $\\boldsymbol L^+ = \\boldsymbol L^{-1}$: "
               "$\\dot{\\boldsymbol e} = -\\lambda\\boldsymbol e$ exactly." if params.N == 3 else
               " With 4 points $\\boldsymbol L$ is $8\\times 6$: $\\dot{\\boldsymbol e} = -\\lambda\\boldsymbol L\\boldsymbol L^{+}"
               "\\boldsymbol e$, and $|\\boldsymbol e|$ never increases."),
            "",
            f"**5.** ${ESTIMATES[params.estimate]}$, then $\\boldsymbol v_c = -\\lambda\\hat{{\\boldsymbol L}}^{{+}}\\boldsymbol e = "
            f"{row(est.v_c)}$. Now $\\dot{{\\boldsymbol e}} = -\\lambda\\boldsymbol L\\hat{{\\boldsymbol L}}^{{+}}\\boldsymbol e$ "
            "with $\\boldsymbol L\\hat{\\boldsymbol L}^{+} \\neq \\boldsymbol I$: the loop still converges from near the goal, "
            "but not exponentially at the rate $\\lambda$, and the points' image paths curve.",
            "",
        ]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def _image_axes(ax, K: cam.Intrinsics) -> None:
    from matplotlib.patches import Rectangle

    w, h = 2 * K.u0, 2 * K.v0
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="#566573", lw=1.2))
    ax.plot([K.u0], [K.v0], marker="+", color="#566573", ms=8)
    ax.set(xlim=(-0.03 * w, 1.03 * w), ylim=(1.03 * h, -0.03 * h), xlabel="u [px]", ylabel="v [px]", aspect="equal")
    ax.grid(alpha=0.25)


def draw_image(ax, K: cam.Intrinsics, pixels, goal_pixels) -> None:
    """The image: the current points (circles, numbered), the desired ones (crosses), the segments between them."""
    _image_axes(ax, K)
    cur, goal = np.reshape(pixels, (-1, 2)), np.reshape(goal_pixels, (-1, 2))
    for i, (a, b) in enumerate(zip(cur, goal)):
        ax.plot([a[0], b[0]], [a[1], b[1]], ls=":", color="0.5", lw=1)
        ax.annotate(f"{i + 1}", a, xytext=(6, 4), textcoords="offset points", fontsize=9, color="#1f4e79")
    ax.plot(cur[:, 0], cur[:, 1], "o", mfc="white", mec="#1f4e79", mew=2, ms=8, ls="none", label="current s")
    ax.plot(goal[:, 0], goal[:, 1], "x", color="#c0392b", mew=2.2, ms=9, ls="none", label="desired s_d")
    ax.legend(loc="best", fontsize=7, framealpha=0.8)


def arm_pixels(params, q) -> np.ndarray:
    """The pixels (u_1, v_1, ...) of the world points seen by the arm's camera at q: where the figure draws them."""
    s, _ = vs.features_at(params.arm.pose(q), np.array(params.points))
    return cam.to_pixels(s, params.K)


def draw_figure(fig, params, sol=None) -> None:
    if on_arm(params):
        from helpers.ui.drawing import draw_base, draw_planar_arm

        ax, ax_img = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.1]})
        draw_base(ax, size=0.06)
        draw_planar_arm(ax, params.q_d, params.lengths, alpha=0.3)
        draw_planar_arm(ax, params.q, params.lengths, label_joints=True)
        P = np.array(params.points)
        ax.plot(P[:, 0], P[:, 1], "s", color="#117a65", ms=7, ls="none", label="points")
        for i, p in enumerate(P):
            ax.annotate(f"{i + 1}", p[:2], xytext=(5, 4), textcoords="offset points", fontsize=9, color="#117a65")
        reach = sum(params.lengths) + 0.1
        ax.set(xlim=(-reach, reach), ylim=(-reach, reach), xlabel="$x_w$ [m]", ylabel="$y_w$ [m]", aspect="equal")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=7)
        draw_image(ax_img, params.K, arm_pixels(params, params.q), arm_pixels(params, params.q_d))
        fig.tight_layout()
        return
    ax = fig.add_subplot()
    draw_image(ax, params.K, params.pixels, params.goal_pixels)


def figure_alt(params, sol=None) -> str:
    if on_arm(params):
        return (f"Left: the planar {params.arm.n}R arm from above at q (solid) and at q_d (faded) with the "
                f"{params.N} world point(s) marked as squares; right: the downward camera's "
                f"{2 * params.intrinsics[2]:g} x {2 * params.intrinsics[3]:g} px image with the point(s) seen at q "
                "(circles) and at q_d (crosses).")
    return (f"The {2 * params.intrinsics[2]:g} x {2 * params.intrinsics[3]:g} px camera image with the {params.N} points "
            "of the current image as numbered circles and the desired image as crosses, each joined to its goal by a "
            "dotted segment; the principal point is marked with a plus.")
