"""The words of family ex5 (inverse dynamics by the recursive Newton-Euler algorithm,
``helpers.exercises.newton_euler``): its title, statement, worked solution and figure (the arm at q with
its DH frames and gravity), and the unit of a joint's torque or force.

``params`` is the family's draw (the joints, gravity's direction, the numbers of the robot's symbols and
the state q, qd, qdd), ``sol`` its solution (the recursion's vectors and torques at the state, and for two
joints the symbolic torques); the formulas are those of ``robots.newton_euler``, the robot's words those
of ``statements.serial_robot``.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from helpers.robots.serial_chain import robot
from helpers.statements.serial_robot import dh_markdown, inertia_latex, latex_in
from helpers.statements.wording import num, row, verified_list


def joint_unit(kind: str) -> str:
    """The unit of tau_i (and of its answers): N m for a revolute joint, N for a prismatic one."""
    return "N m" if kind == "R" else "N"


def _gravity_text(gravity: str) -> str:
    return f"{gravity[0]}z_0" if gravity == "-z0" else f"{gravity[0]}{gravity[1]}_0"


def title(params, sol=None) -> str:
    shape = "planar" if params.planar else "spatial"
    asked = ", symbolic tau" if params.n == 2 else ""
    return f"Newton-Euler: {shape} {params.kinds} arm, gravity {params.gravity}{asked}"


def figure_alt(params, sol=None) -> str:
    return (f"The {params.kinds} arm drawn in 3D at q = ({', '.join(f'{x:g}' for x in params.q)}), with the origins "
            f"O_0 to O_{params.n} of its DH frames joined by the links, each frame's axes x (red), y (green), z (blue), "
            f"and an arrow for gravity along {params.gravity}")


def draw_figure(fig, params, sol=None) -> None:
    """The arm at q with its DH frames (``ui.arm3d``) and a gravity arrow."""
    from helpers.ui.arm3d import draw_dh_arm, frames_function

    R = robot(params.chain)
    lengths = [params.values[R.params.index(s)] for s in R.lengths]
    frames = frames_function(R.table, R.lengths)(params.q, lengths)
    ax = fig.add_subplot(projection="3d")
    first = params.joints[0]
    column = 0.3 if (first.kind == "R" and not first.a and not first.d) else 0.0
    arts = draw_dh_arm(ax, frames, axis_length=0.12, column=column)
    # the arm fills the picture: a cube around its joints (and the base column), not around its reach
    points = np.vstack([frames[:, :3, 3], [[0.0, 0.0, -column]]])
    centre = (points.max(axis=0) + points.min(axis=0)) / 2
    half = max(float(np.ptp(points, axis=0).max()) / 2 + 0.15, 0.3)
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        set_lim(c - half, c + half)
    g = np.array(params.g_direction, dtype=float) * 0.5 * half
    start = centre + np.array([-0.75, -0.75, 0.75]) * half - 0.5 * g
    ax.quiver(*start, *g, color="#6c3483", lw=2, arrow_length_ratio=0.3)
    ax.text(*(start + g), r"$g_0$", color="#6c3483")
    ax.view_init(elev=20, azim=-60)
    fig.subplots_adjust(left=0.0, right=0.95, bottom=0.02, top=1.0)
    return arts


def _numbers_text(params) -> str:
    R = robot(params.chain)
    units = lambda s: "kg" if s.name.startswith("m") else ("kg m²" if s.name.startswith("I") else "m")  # noqa: E731
    return ", ".join(f"${sp.latex(s)} = {v:g}$ {units(s)}" for s, v in zip(R.params, params.values))


def _state_text(params) -> str:
    unit = lambda kind, s: ("rad" if kind == "R" else "m") + s  # noqa: E731
    parts = []
    for name, vec, suffix in (("\\boldsymbol q", params.q, ""), ("\\dot{\\boldsymbol q}", params.qd, "/s"),
                              ("\\ddot{\\boldsymbol q}", params.qdd, "/s²")):
        units = ", ".join(unit(k, suffix) for k in params.kinds)
        parts.append(f"${name} = ({', '.join(f'{x:g}' for x in vec)})$ ({units})")
    return ", ".join(parts)


#: The links' inertial assumption as the statement words it: the distance d_ci is measured from the
#: point that each link's line names (``com_text``), not from "the joint".
CYLINDER = ("each link is a body of revolution about its axis ($x_i$ when $a_i \\neq 0$, otherwise $z_{i-1}$): its "
            "centre of mass $c_i$ lies on that axis at distance $d_{ci}$ from a point of the joint axis $z_{i-1}$, given "
            "for each link below (for a link along $z_{i-1}$: $O_{i-1}$ for a revolute one, $O_i$ for a prismatic one; "
            "for a link along $x_i$: the foot $O_i - a_i\\boldsymbol x_i$ of the common normal), and its principal "
            "axes of inertia are along frame $i$, two of the moments being equal")


def com_text(i: int, joint, row, q) -> str:
    """Where link i's centre of mass is, as a point of the frames (``serial_chain.link_inertia``'s cylinder
    case, ^ir_ci read back): ``c_i = P + d_ci u`` with P the origin d_ci is measured from and u the axis."""
    x, z, dc = rf"\boldsymbol x_{{{i}}}", rf"\boldsymbol z_{{{i - 1}}}", rf"d_{{c{i}}}"
    if joint.a:                       # ^ir_ci = (d_ci - a_i, 0, 0): from the foot of a_i on z_{i-1}, along x_i
        foot = f"O_{{{i - 1}}}" if row.d == 0 else f"O_{{{i - 1}}} + {latex_in(row.d, q)}\\,{z}"
        return f"c_{{{i}}} = {foot} + {dc}\\,{x}"
    if joint.kind == "R" and joint.d:  # ^ir_ci = (d_ci - d_i) ^iz_{i-1}: from O_{i-1}, towards O_i
        return f"c_{{{i}}} = O_{{{i - 1}}} + {dc}\\,{z}"
    origin = f"O_{{{i - 1}}}" if joint.kind == "R" else f"O_{{{i}}}"   # ^ir_ci = -d_ci ^iz_{i-1} (O_{i-1} = O_i for R)
    return f"c_{{{i}}} = {origin} - {dc}\\,{z}"


def statement(params, sol) -> str:
    R, n = robot(params.chain), params.n
    q = R.table.q
    links = "\n".join(rf"- link {i}: mass $m_{{{i}}}$, ${{}}^{{{i}}}\boldsymbol r_{{c{i}}} = {latex_in(L.r_c, q)}$ "
                      rf"(${com_text(i, j, row, q)}$), ${{}}^{{{i}}}\boldsymbol I_{{c{i}}} = {inertia_latex(L.I_c, q)}$"
                      for i, (L, j, row) in enumerate(zip(R.links, params.joints, R.table.rows), start=1))
    g = _gravity_text(params.gravity)
    items = []
    if n == 2:
        items.append(r"Give the joint torques (forces, for a prismatic joint) $\tau_1$ and $\tau_2$ as functions of "
                     r"$\boldsymbol q$, $\dot{\boldsymbol q}$, $\ddot{\boldsymbol q}$, the symbols of the table and of the "
                     r"links, and $g_0$ (symbolic).")
    items += [rf"At the given state, give the forward recursion's ${{}}^{{{n}}}\boldsymbol\omega_{{{n}}}$, "
              rf"${{}}^{{{n}}}\dot{{\boldsymbol\omega}}_{{{n}}}$ and ${{}}^{{{n}}}\boldsymbol a_{{c{n}}}$ of the last link.",
              r"At the same state, give the backward recursion's ${}^i\boldsymbol f_i$ and ${}^i\boldsymbol n_i$ for "
              + ", ".join(f"$i = {i}$" for i in range(n, 0, -1)) + ".",
              r"Give $\tau_i$ of every joint at that state."]
    asked = "\n".join(f"{k}. {item}" for k, item in enumerate(items, start=1))
    shape = "planar" if params.planar else "spatial"
    return (f"The {n}-joint {shape} robot ({params.kinds}) of the figure has the Denavit-Hartenberg table (standard "
            f"convention, joint variables $q_i$):\n\n{dh_markdown(R)}\n\n"
            f"Inertial data, in frame $i$: {CYLINDER}.\n\n{links}\n\n"
            f"Gravity acts along ${g}$: $\\boldsymbol g_0 = g_0\\,{row(params.g_direction, 0)}^T$ in frame 0, "
            f"$g_0 = {params.g0:g}$ m/s². The numbers: {_numbers_text(params)}. The state: {_state_text(params)}.\n\n"
            f"Use the recursive Newton-Euler algorithm with the base at rest and gravity as an acceleration of the base, "
            f"${{}}^0\\boldsymbol\\omega_0 = {{}}^0\\dot{{\\boldsymbol\\omega}}_0 = \\boldsymbol 0$, "
            f"${{}}^0\\boldsymbol a_0 = -\\boldsymbol g_0$ (so that ${{}}^i\\boldsymbol a_{{ci}}$ is the acceleration of the centre "
            f"of mass minus $\\boldsymbol g_0$), and no load on the end effector. Every vector of link $i$ is expressed "
            f"in frame $i$; ${{}}^i\\boldsymbol f_i$ and ${{}}^i\\boldsymbol n_i$ are the force and the moment about $O_{{i-1}}$ "
            f"that link $i-1$ exerts on link $i$. Friction and the inertias of the motors are neglected, so $\\tau_i$ is "
            f"the projection on the joint axis $z_{{i-1}}$ of what link $i-1$ exerts on link $i$: "
            f"$\\tau_i = {{}}^i\\boldsymbol n_i^T\\,{{}}^i\\boldsymbol z_{{i-1}}$ for a revolute joint, "
            f"$\\tau_i = {{}}^i\\boldsymbol f_i^T\\,{{}}^i\\boldsymbol z_{{i-1}}$ for a prismatic one. "
            f"Give numbers to at least 4 significant digits, in SI units.\n\n"
            f"Asked:\n\n{asked}\n")


def _vec(v) -> str:
    return row(v, 4)


def solution_text(params, sol, checks=()) -> str:
    n, res = params.n, sol.result
    R = robot(params.chain)
    q = R.table.q
    out = [r"**The recursions** (``robots.newton_euler``; $\sigma_i = 1$ for a prismatic joint, "
           r"${}^i\boldsymbol z_{i-1} = {}^{i-1}R_i^T\boldsymbol z$, ${}^i\boldsymbol r_{i-1,i} = (a_i, d_i\sin\alpha_i, d_i\cos\alpha_i)$):"
           "\n\n$$ {}^i\\boldsymbol\\omega_i = {}^{i-1}R_i^T({}^{i-1}\\boldsymbol\\omega_{i-1} + (1-\\sigma_i)\\dot q_i\\boldsymbol z),\\quad "
           "{}^i\\dot{\\boldsymbol\\omega}_i = {}^{i-1}R_i^T({}^{i-1}\\dot{\\boldsymbol\\omega}_{i-1} + (1-\\sigma_i)(\\ddot q_i\\boldsymbol z + "
           "\\dot q_i\\,{}^{i-1}\\boldsymbol\\omega_{i-1}\\times\\boldsymbol z)) $$\n\n"
           "$$ {}^i\\boldsymbol a_i = {}^{i-1}R_i^T({}^{i-1}\\boldsymbol a_{i-1} + \\sigma_i\\ddot q_i\\boldsymbol z) + "
           "2\\sigma_i\\dot q_i\\,{}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol z_{i-1} + {}^i\\dot{\\boldsymbol\\omega}_i\\times{}^i\\boldsymbol r_{i-1,i} + "
           "{}^i\\boldsymbol\\omega_i\\times({}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol r_{i-1,i}),\\quad "
           "{}^i\\boldsymbol a_{ci} = {}^i\\boldsymbol a_i + {}^i\\dot{\\boldsymbol\\omega}_i\\times{}^i\\boldsymbol r_{ci} + "
           "{}^i\\boldsymbol\\omega_i\\times({}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol r_{ci}) $$\n\n"
           "$$ {}^i\\boldsymbol f_i = {}^iR_{i+1}{}^{i+1}\\boldsymbol f_{i+1} + m_i\\,{}^i\\boldsymbol a_{ci},\\quad "
           "{}^i\\boldsymbol n_i = {}^iR_{i+1}{}^{i+1}\\boldsymbol n_{i+1} + ({}^i\\boldsymbol r_{i-1,i} + {}^i\\boldsymbol r_{ci})\\times{}^i\\boldsymbol f_i "
           "- {}^i\\boldsymbol r_{ci}\\times{}^iR_{i+1}{}^{i+1}\\boldsymbol f_{i+1} + {}^i\\boldsymbol I_{ci}{}^i\\dot{\\boldsymbol\\omega}_i + "
           "{}^i\\boldsymbol\\omega_i\\times({}^i\\boldsymbol I_{ci}{}^i\\boldsymbol\\omega_i) $$\n\n"
           "$$ \\tau_i = {}^i\\boldsymbol n_i^T\\,{}^i\\boldsymbol z_{i-1}\\ \\text{(revolute)},\\qquad "
           "\\tau_i = {}^i\\boldsymbol f_i^T\\,{}^i\\boldsymbol z_{i-1}\\ \\text{(prismatic)} $$\n",
           "with ${}^0\\boldsymbol\\omega_0 = {}^0\\dot{\\boldsymbol\\omega}_0 = \\boldsymbol 0$, ${}^0\\boldsymbol a_0 = -\\boldsymbol g_0 = "
           f"{_vec(-params.g_vector)}$ and ${{}}^{{{n + 1}}}\\boldsymbol f_{{{n + 1}}} = {{}}^{{{n + 1}}}\\boldsymbol n_{{{n + 1}}} = \\boldsymbol 0$.\n"]
    if sol.tau_symbolic is not None:
        taus = "\n".join(f"$$ \\tau_{{{i + 1}}} = {latex_in(sol.tau_symbolic[i], q)} $$" for i in range(n))
        out.append("**Symbolic torques.** Running the recursion on symbols and collecting:\n\n" + taus + "\n")
    lines = []
    for i in range(n):
        k = i + 1
        lines.append(f"- link {k}: ${{}}^{{{k}}}\\boldsymbol\\omega_{{{k}}} = {_vec(res.omega[i])}$, "
                     f"${{}}^{{{k}}}\\dot{{\\boldsymbol\\omega}}_{{{k}}} = {_vec(res.omega_dot[i])}$, "
                     f"${{}}^{{{k}}}\\boldsymbol a_{{{k}}} = {_vec(res.a[i])}$, ${{}}^{{{k}}}\\boldsymbol a_{{c{k}}} = {_vec(res.a_c[i])}$")
    out.append("**Forward recursion at the state** (rad/s, rad/s², m/s²):\n\n" + "\n".join(lines) + "\n")
    lines = [f"- link {i + 1}: ${{}}^{{{i + 1}}}\\boldsymbol f_{{{i + 1}}} = {_vec(res.f[i])}$ N, "
             f"${{}}^{{{i + 1}}}\\boldsymbol n_{{{i + 1}}} = {_vec(res.n[i])}$ N m" for i in reversed(range(n))]
    out.append("**Backward recursion:**\n\n" + "\n".join(lines) + "\n")
    out.append("**Joint torques:** " + ", ".join(f"$\\tau_{{{i + 1}}} = {num(res.tau[i])}$ {joint_unit(params.kinds[i])}"
                                                 for i in range(n)) + ".\n")
    if checks:
        out.append(verified_list(checks, of="the recursion"))
    return "\n".join(out)
