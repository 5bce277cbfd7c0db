"""Exercise 4 in the book: the printed solution against the derived model, the fault scenario, the panel.

The mathematics lives in ``pr_robot`` (the model), ``residual`` (the momentum residual, any model)
and ``pr_sim`` (the closed loop with a fault); this module only wires them to the notebook.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp
from matplotlib.patches import FancyArrowPatch

from helpers.ui.animation import animation_html
from helpers.ui.drawing import draw_pr_robot
from helpers.robots.pr_robot import QD, I_c2, d_c2, g0, m1, m2, pr_model, q1, q2, qd1, qd2
from helpers.control.fault_sim import Fault, PDGravity, Simulation, simulate, simulate_lsoda
from helpers.control.residual import (MomentumTerms, alpha, generalized_momentum, residual_from_momentum,
                                      trapezoid_update)

#: Numbers used by the simulations of the book (the exam gives none): a 1 m rod of 3 kg as link 2.
VALUES = {m1: 5.0, m2: 3.0, d_c2: 0.5, I_c2: 0.25, g0: 9.81}
#: Length of link 2 for the drawings (it does not enter the dynamics).
L2 = 1.0


# ---------------------------------------------------------------------------------------------------
# The printed solution, transcribed as it is printed (a claim to check)
# ---------------------------------------------------------------------------------------------------
u1, r1, k1, t = sp.symbols("u1 r1 k1 t", real=True)
qdd1, qdd2 = sp.symbols("qdd1 qdd2", real=True)
c2, s2 = sp.cos(q2), sp.sin(q2)

PRINTED = {
    "M": sp.Matrix([[m1 + m2, -m2 * d_c2 * c2], [-m2 * d_c2 * c2, I_c2 + m2 * d_c2**2]]),
    "c": sp.Matrix([m2 * d_c2 * s2 * qd2**2, 0]),
    "g": g0 * sp.Matrix([-(m1 + m2), m2 * d_c2 * c2]),
    "alpha_1": -(m1 + m2) * g0,
    "p_1": (m1 + m2) * qd1 - m2 * d_c2 * c2 * qd2,
    # (16): r1 = k1 ( int (integrand) dtau + tail ),  r1(0) = 0
    "(16) integrand": u1 + (m1 + m2) * g0 - r1,
    "(16) outside the integral": m2 * d_c2 * c2 * qd2 - (m1 + m2) * qd1,
    # first line of the printed derivative of (16)
    "d(16)/dt": k1 * ((u1 + (m1 + m2) * g0 - r1) + m2 * d_c2 * c2 * qdd2 - m2 * d_c2 * s2 * qd2**2 - (m1 + m2) * qdd1),
    "r_1(t) for u_f1 = 2": 2 * (1 - sp.exp(-k1 * t)),
}


def derived() -> dict[str, sp.Expr]:
    """The same quantities derived by code (model, alpha, p, the residual (15) and its solution)."""
    model = pr_model()
    alpha_1, p_1 = alpha(model)[0], generalized_momentum(model)[0]
    outside = -p_1  # -(p_1 - p_1(0)) with the footnote's start at rest, qd(0) = 0
    along = {qd1: qdd1, qd2: qdd2}  # d/dt of an expression in (q, qd): (d/dq) qd + (d/dqd) qdd
    d_outside = sum(sp.diff(outside, x) * xd for x, xd in ((q1, qd1), (q2, qd2))) + sum(
        sp.diff(outside, v) * along[v] for v in QD)
    r = sp.Function("r")
    response = sp.dsolve(sp.Eq(r(t).diff(t), k1 * (2 - r(t))), r(t), ics={r(0): 0}).rhs
    return {
        "M": model.M, "c": model.c, "g": model.g, "alpha_1": alpha_1, "p_1": p_1,
        "(16) integrand": u1 - alpha_1 - r1,
        "(16) outside the integral": outside,
        "d(16)/dt": sp.expand(k1 * ((u1 - alpha_1 - r1) + d_outside)),
        "r_1(t) for u_f1 = 2": response,
    }


def printed_vs_derived() -> list[tuple[str, sp.Expr, sp.Expr, bool]]:
    """Rows (name, printed, derived, equal?), equality decided by sympy simplification of the difference."""
    ours = derived()
    rows = []
    for name, printed in PRINTED.items():
        diff = sp.simplify(sp.sympify(printed) - ours[name])
        equal = diff == sp.zeros(*diff.shape) if isinstance(diff, sp.MatrixBase) else diff == 0
        rows.append((name, printed, ours[name], bool(equal)))
    return rows


def comparison_table() -> str:
    """The printed-vs-derived rows as a fixed-width text table."""
    lines = [f"{'quantity':<28}{'printed = derived':<20}derived", "-" * 100]
    for name, _printed, ours, equal in printed_vs_derived():
        shown = sp.sstr(ours.tolist() if isinstance(ours, sp.MatrixBase) else ours)
        lines.append(f"{name:<28}{'yes' if equal else 'NO':<20}{shown}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------------
# The fault scenario
# ---------------------------------------------------------------------------------------------------
#: PD + gravity compensation moving the robot from rest at q = 0 to q_d (it keeps moving while faulty).
CONTROL = PDGravity(q_d=(0.4, np.pi / 4), Kp=(200.0, 100.0), Kd=(40.0, 20.0))
T_FINAL = 3.0
RATE = 1000.0


def simulate_fault(fault: Fault, q0=(0.0, 0.0), qd0=(0.0, 0.0), t_final: float = T_FINAL, rate: float = RATE,
                   fast: bool = False) -> Simulation:
    """The PR robot under ``CONTROL`` with the fault u_f subtracted from the command, sampled at ``rate``.

    ``fast`` (the panel's path): the compiled field integrated by LSODA (``pr_sim.simulate_lsoda``),
    same tolerances; otherwise ``solve_ivp`` DOP853 (``pr_sim.simulate``).
    """
    run = simulate_lsoda if fast else simulate
    return run(pr_model(), VALUES, CONTROL, fault, q0, qd0, t_final, rate)


@lru_cache(maxsize=1)
def momentum_terms() -> MomentumTerms:
    """p and alpha of the PR model with the book's numbers (lambdified once)."""
    return MomentumTerms(pr_model(), VALUES)


def residual_of(sim: Simulation, k) -> np.ndarray:
    """r(t_k) of (15) from the simulation's sampled q, qd, u (K = k I, or diagonal gains)."""
    p, beta = momentum_terms().along(sim.q, sim.qd, sim.u)
    return residual_from_momentum(sim.t, p, beta, k)


def printed_residual_16(sim: Simulation, k: float) -> np.ndarray:
    """r_1 by the letter of (16), r1 = k1 (int (u1 + (m1+m2) g0 - r1) + m2 d_c2 c2 qd2 - (m1+m2) qd1), no p_1(0).

    Same trapezoidal discretization as ``residual``; at t = 0 it gives k1 (0 - p_1(0)), which is zero
    only when the robot starts at rest (the printed footnote).
    """
    integrand = PRINTED["(16) integrand"].subs(r1, 0).subs(VALUES)  # u1 + (m1 + m2) g0
    outside = PRINTED["(16) outside the integral"].subs(VALUES)  # the printed -p_1
    f = sp.lambdify((q1, q2, qd1, qd2, u1), sp.Matrix([integrand, outside]), modules="numpy")
    terms = np.array([np.asarray(f(*q, *qd, u[0]), dtype=float).ravel() for q, qd, u in zip(sim.q, sim.qd, sim.u)])
    beta, minus_p = terms[:, :1], terms[:, 1:]
    K = np.array([[float(k)]])
    r = np.zeros(sim.t.size)
    last = (np.zeros(1), beta[0], K @ minus_p[0])  # r_1(0) = k1 (0 - p_1(0))
    r[0] = last[2][0]
    for i in range(1, sim.t.size):
        last = trapezoid_update(last, beta[i], -minus_p[i], sim.t[i] - sim.t[i - 1], K)
        r[i] = last[2][0]
    return r


def first_order_response(fault: Fault, k: float, t) -> np.ndarray:
    """y with ydot = k (u_f - y), y(0) = 0, in closed form for each fault shape (the theory for r_1)."""
    t = np.asarray(t, dtype=float)
    tau = np.maximum(t - fault.onset, 0.0)
    a = fault.size
    if fault.shape == "none":
        return np.zeros_like(t)
    if fault.shape == "step":
        return a * (1 - np.exp(-k * tau))

    if fault.shape == "ramp":
        def ramp(s):  # response to a (t - onset)/rise, from the onset
            return a / fault.rise * (s - (1 - np.exp(-k * s)) / k)
        return ramp(tau) - ramp(np.maximum(tau - fault.rise, 0.0))
    w = 2 * np.pi * fault.frequency
    return a * k / (k**2 + w**2) * (k * np.sin(w * tau) - w * np.cos(w * tau) + w * np.exp(-k * tau))


def draw_motion(ax, sim: Simulation, every: float = 0.1, until: float = 0.6):
    """The PR robot (Fig. 2 reconstructed): faint poses every ``every`` s up to ``until``, the last pose solid."""
    rail = (-0.45, 1.1)
    for i in range(0, int(round(until * RATE)) + 1, int(round(every * RATE))):
        for artist in draw_pr_robot(ax, sim.q[i], VALUES[d_c2], L2, rail=rail, annotate=False):
            artist.set_alpha(0.2)
    draw_pr_robot(ax, sim.q[-1], VALUES[d_c2], L2, rail=rail, annotate=False)
    ax.add_patch(FancyArrowPatch((-0.75, 0.3), (-0.75, -0.4), arrowstyle="-|>", mutation_scale=14, lw=1.5))
    ax.annotate("$g_0$", (-0.7, -0.1), fontsize=12)
    ax.annotate("$q_1$ (down)", (0.0, -sim.q[-1, 0]), xytext=(-75, -22), textcoords="offset points",
                color="#b03a2e", fontsize=11)
    ax.annotate(f"faint: t = 0, {every:g}, ..., {until:g} s\nsolid: t = {sim.t[-1]:g} s", (0.25, -0.95), fontsize=9)
    ax.set_xlim(-1.0, 1.2)
    ax.set_ylim(-1.1, 0.55)
    ax.set_aspect("equal")
    ax.axis("off")


def animate_fault(sim: Simulation, r: np.ndarray, until: float = 1.0, frames: int = 40, dpi: int = 70):
    """A FuncAnimation: the robot moving (left) while r_1 builds up towards u_f1 (right)."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    fig, (ax_robot, ax_r) = plt.subplots(1, 2, figsize=(8.4, 3.4), dpi=dpi, gridspec_kw=dict(width_ratios=[1, 1.4]))
    last = int(round(until * RATE))
    index = np.linspace(0, last, frames).round().astype(int)
    ax_r.plot(sim.t[:last + 1], sim.u_f[:last + 1, 0], "--", color="0.4", label="$u_{f1}$")
    (line1,) = ax_r.plot([], [], color="#b03a2e", lw=2.2, label="$r_1$")
    (line2,) = ax_r.plot([], [], color="#1f4e79", lw=1.5, label="$r_2$")
    ax_r.set_xlim(0, until)
    ax_r.set_ylim(min(-0.2, sim.u_f[:, 0].min() - 0.2), max(0.2, sim.u_f[:, 0].max() + 0.3))
    ax_r.set_xlabel("t [s]")
    ax_r.set_ylabel("[N], [Nm]")
    ax_r.legend(loc="center right", fontsize=8)
    ax_r.grid(alpha=0.3)
    fig.tight_layout()

    def frame(j):
        i = index[j]
        ax_robot.clear()
        draw_pr_robot(ax_robot, sim.q[i], VALUES[d_c2], L2, rail=(-0.45, 1.1), annotate=False)
        ax_robot.set_xlim(-0.6, 1.2)
        ax_robot.set_ylim(-1.1, 0.55)
        ax_robot.set_aspect("equal")
        ax_robot.axis("off")
        ax_robot.set_title(f"t = {sim.t[i]:.2f} s", fontsize=10)
        line1.set_data(sim.t[:i + 1], r[:i + 1, 0])
        line2.set_data(sim.t[:i + 1], r[:i + 1, 1])
        return line1, line2

    return FuncAnimation(fig, frame, frames=frames, interval=100, blit=False)


def animate_fault_html(sim: Simulation, r: np.ndarray, until: float = 1.0, frames: int = 40, dpi: int = 70):
    """``animate_fault`` as the book's accessible player (``helpers.ui.animation``), with a text alternative
    that says what it shows."""
    anim = animate_fault(sim, r, until=until, frames=frames, dpi=dpi)
    last = int(round(until * RATE))
    alt = (f"Animation, {frames} frames over t = 0 to {until:g} s. Left: the PR robot, its base sliding on the "
           f"rail and its link turning, as it moves with the faulty actuator. Right: the residual r_1 rises "
           f"towards the fault u_f1 (dashed), reaching {r[last, 0]:.2f} N of {sim.u_f[last, 0]:.2f} N at "
           f"t = {sim.t[last]:g} s, while r_2 stays near zero (at most {np.abs(r[:last + 1, 1]).max():.1e} Nm).")
    return animation_html(anim, alt, label="the fault animation")
