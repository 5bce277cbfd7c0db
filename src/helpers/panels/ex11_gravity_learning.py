"""The ex11 notebook's slider panel: the scale of K_P, the learning gain gamma and the set point q_d ->
the iterates q_k and u_k of the iterative learning of gravity, converging to (q_d, g(q_d)) or not.

Each iterate is a rest point gamma K_P (q_d - q_k) + u_{k-1} = g(q_k), found by the library's root finder
from q_{k-1} (``control.gravity_learning.learning_iterates``), not by a simulation: ``compute`` runs numpy
and scipy's ``root`` only (no sympy, no integration), 8 iterates a move (about 1 ms an iterate on an idle
core; 25-30 ms a move measured at load 7 on 2 cores). Where gamma lambda_min(K_P) <= alpha the rest point
of an iteration need not be unique (which one the arm reaches depends on its motion, not on the data):
``compute`` says so in a message instead of guessing. The readout gives
lambda_min(K_P), alpha, the course's conditions (a) lambda_min(K_P) > alpha, (b) gamma >= 2, the
contraction condition gamma lambda_min(K_P) > 2 alpha and its factor rho.

The panel is built from a variant's ``data`` (its arm, K_P, gamma, q_d and q_0), by default ex11 seed
``SEED``, the notebook's instance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from helpers.control import gravity_learning as gl
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 15
ITERATIONS = 8
SCALE_RANGE = (0.1, 3.0, 0.05)      # K_P = scale * (the variant's K_P)
GAMMA_RANGE = (0.5, 6.0, 0.1)
Q_D_RANGE = (-3.14, 3.14, 0.01)     # rad
FLOOR = 1e-12                       # errors below this are drawn at it (log axis)
COLORS = ("#1f4e79", "#b03a2e")


@dataclass(frozen=True)
class Instance:
    """The variant's arm, its gain, and its initial configuration (u_0 = 0)."""

    arm: gl.Arm
    K_P: np.ndarray
    q_0: np.ndarray
    gamma: float
    q_d: np.ndarray

    @classmethod
    def from_data(cls, data: dict) -> "Instance":
        arm = gl.Arm(data["link_lengths"], data["com_distances"], data["masses"], data["inertias"], data["g0"])
        return cls(arm, np.array(data["K_P"], dtype=float), np.array(data["q_0"], dtype=float),
                   float(data["gamma"]), np.array(data["q_d"], dtype=float))


@dataclass
class Result:
    k: np.ndarray                 # 0..N
    q: np.ndarray                 # (N + 1, n) iterates
    u: np.ndarray
    error: np.ndarray             # ||q_k - q_d||
    bound: np.ndarray             # rho^(k-1) ||q_1 - q_d|| for k >= 1 (nan when rho >= 1)
    g_d: np.ndarray
    q_d: np.ndarray
    conditions: dict
    scale: float
    gamma: float
    K_P: np.ndarray
    u_max: float                  # the axis of u: max_j gbar_j, |u_k| <= gbar (u_k = g(q_k))


def compute(instance: Instance, scale: float, gamma: float, q_d) -> Result:
    """The iterates for K_P = scale * instance.K_P, gamma and q_d, from q_0 with u_0 = 0 (no sympy, no simulation)."""
    if not scale > 0 or not gamma > 0:
        raise ValueError("the scale of K_P and gamma must be > 0")
    K_P = scale * instance.K_P
    q_d = np.asarray(q_d, dtype=float)
    lam, alpha = gl.lambda_min(np.diag(K_P)), gl.gravity_bound(instance.arm)
    if not gamma * lam > alpha:
        raise ValueError(f"γλ_min(K_P) = {gamma * lam:.4g} ≤ α = {alpha:.4g} N m/rad: the rest point of an iteration "
                         "need not be unique, so which one the arm reaches depends on the motion, not on the data: "
                         "raise γ or K_P")
    it = gl.learning_iterates(instance.arm, K_P, q_d, gamma, ITERATIONS, q_0=instance.q_0)
    cond = gl.convergence_conditions(instance.arm, K_P, gamma)
    error = gl.iterate_errors(it, q_d)
    k = np.arange(ITERATIONS + 1)
    rho = cond["rho"]
    bound = np.full(k.size, np.nan)
    if math.isfinite(rho) and rho < 1:
        bound[1:] = error[1] * rho ** (k[1:] - 1.0)
    return Result(k, it.q, it.u, error, bound, gl.gravity(instance.arm, q_d), q_d, cond, scale, gamma, K_P,
                  float(gl.gravity_max(instance.arm).max()))


def _build(fig, r: Result) -> dict:
    ax_e, ax_u = fig.subplots(2, 1, sharex=True)
    (e_line,) = ax_e.semilogy([], [], "o-", color="#1f4e79", lw=1.8, ms=4, label=r"$\|q_k - q_d\|$")
    (b_line,) = ax_e.semilogy([], [], "--", color="#7f8c8d", lw=1.2, label=r"$\rho^{k-1}\|q_1 - q_d\|$")
    n = r.q.shape[1]
    u_lines, g_lines = [], []
    for j in range(n):
        (line,) = ax_u.plot([], [], "o-", color=COLORS[j], lw=1.8, ms=4, label=f"$u_{{k,{j + 1}}}$")
        g_line = ax_u.axhline(0.0, color=COLORS[j], ls=":", lw=1.3, label=f"$g_{j + 1}(q_d)$")
        u_lines.append(line)
        g_lines.append(g_line)
    for artist in (e_line, b_line, *u_lines, *g_lines):
        artist.set_animated(True)
    ax_e.set_ylabel("error [rad]")
    ax_u.set_ylabel("$u_k$ [N m]")
    ax_u.set_xlabel("iteration $k$")
    ax_e.set_xlim(0, r.k[-1])
    ax_e.set_ylim(FLOOR, 10.0)
    for ax, where in ((ax_e, "lower left"), (ax_u, "upper right")):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc=where, ncol=2, framealpha=0.9)
    fig.tight_layout()
    return dict(axes=(ax_e, ax_u), e=e_line, b=b_line, u=u_lines, g=g_lines)


def _update(a: dict, r: Result) -> None:
    a["e"].set_data(r.k, np.maximum(r.error, FLOOR))
    a["b"].set_data(r.k, np.maximum(r.bound, FLOOR))
    for j, (line, g_line) in enumerate(zip(a["u"], a["g"])):
        line.set_data(r.k, r.u[:, j])
        g_line.set_ydata([r.g_d[j]] * 2)
    # fixed at the bound |u_k| <= gbar for every slider value: one kept picture of the axes serves every move,
    # and a move of q_d shows g(q_d) moving against a still scale
    lim = stepped(1.2 * r.u_max)
    a["axes"][1].set_ylim(-lim, lim)


draw = persistent_draw(_build, _update)


def verdict(r: Result) -> str:
    c = r.conditions
    if c["contraction"]:
        return "converges (γλ<sub>min</sub> > 2α: a contraction)"
    if r.error[-1] < 1e-6 * max(r.error[1], 1e-300):
        return "converges here, without the guarantee (γλ<sub>min</sub> ≤ 2α)"
    return "no contraction guarantee (γλ<sub>min</sub> ≤ 2α)"


def readout(r: Result) -> str:
    c = r.conditions
    rho = f"{c['rho']:.3f}" if math.isfinite(c["rho"]) else "∞"
    yes = lambda b: "yes" if b else "no"  # noqa: E731
    return (f"K<sub>P</sub> = diag({', '.join(f'{k:.4g}' for k in r.K_P)}) N m/rad, γ = {r.gamma:.2f}: "
            f"λ<sub>min</sub>(K<sub>P</sub>) = {c['lambda_min']:.4g}, α = {c['alpha']:.4g} N m/rad; "
            f"(a) λ<sub>min</sub> > α: {yes(c['a'])}, (b) γ ≥ 2: {yes(c['b'])}; ρ = <b>{rho}</b>; "
            f"<b>{verdict(r)}</b>; after {r.k[-1]} iterations ‖q − q<sub>d</sub>‖ = {r.error[-1]:.2e} rad, "
            f"u = ({', '.join(f'{x:.4f}' for x in r.u[-1])}) against g(q<sub>d</sub>) = "
            f"({', '.join(f'{x:.4f}' for x in r.g_d)}) N m")


def picture_alt(r: Result) -> str:
    c = r.conditions
    return (f"Top: the error of the learning iterates against the iteration k on a log scale, from "
            f"{r.error[0]:.3f} rad at q_0 to {r.error[-1]:.2e} rad after {r.k[-1]} iterations"
            + (f", under the dashed contraction bound with rho = {c['rho']:.3f}" if c["contraction"] else "")
            + f"; bottom: the compensation u_k, each joint against its target g(q_d) dotted "
            f"({', '.join(f'{x:.3f}' for x in r.g_d)} N m).")


def _slider(description: str, value: float, bounds: tuple[float, float, float], fmt: str = ".2f") -> widgets.FloatSlider:
    lo, hi, step = bounds
    value = min(max(round(value / step) * step, lo), hi)
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=description, readout_format=fmt,
                               style={"description_width": "initial"}, layout=widgets.Layout(width="330px"))


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a variant's data (default: ex11 seed SEED), its sliders at that variant's values."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex11", SEED).data
    inst = Instance.from_data(data)
    n = inst.arm.n
    controls = {"scale": _slider("K_P scale", 1.0, SCALE_RANGE),
                "gamma": _slider("γ", inst.gamma, GAMMA_RANGE, ".1f")}
    for j in range(n):
        controls[f"q_d{j + 1}"] = _slider(f"q_d{j + 1} [rad]" if n > 1 else "q_d [rad]", inst.q_d[j], Q_D_RANGE)

    def compute_values(scale, gamma, **q):
        return compute(inst, scale, gamma, [q[f"q_d{j + 1}"] for j in range(n)])

    return Panel(controls, compute_values, draw, readout, figsize=(6.0, 4.4), alt=picture_alt)


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex11 ``seed``: the draws as ``variant.run`` makes them (redrawn while
    rejected), solved by the family, and the verified variant of ``generate`` (which the tests compare)."""
    from helpers.exercises import generate
    from helpers.exercises import gravity_learning as F
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex11", seed)
