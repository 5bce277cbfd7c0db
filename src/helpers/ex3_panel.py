"""Exercise 3 slider panel: K_P, K_D, the joint stiffness K and theta_d -> a short simulation of motor PD.

``compute`` runs only lambdified numbers (``ElasticSimulator``, built once); ``draw`` plots q, theta
and V(t); ``readout`` gives the settling time. Every gain is a scalar times the identity.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from .elastic import planar_2r_elastic
from .elastic_sim import ElasticSimulator, Trajectory, settling_time, simulate
from .panel import Panel

# The planar 2R of the notebook (SI units): link lengths, CoM distances, masses, inertias about the
# CoM, joint stiffness and motor inertias.
LINKS = dict(l1=0.5, l2=0.4, d1=0.25, d2=0.2, m1=2.0, m2=1.5, I1=0.04, I2=0.02)
ELASTIC = dict(k1=50.0, k2=30.0, B_m1=0.2, B_m2=0.1)
EXAMPLE = {**LINKS, **ELASTIC}
GAINS = dict(K_P=(20.0, 15.0), K_D=(5.0, 3.0))
SETTLING_BAND = 0.02  # of the largest step max_i |theta_di - theta_i(0)|
PANEL_HORIZON = 4.0


@dataclass
class PanelResult:
    trajectory: Trajectory
    settling: float
    band: float
    V_increase: float  # max_k V(t_{k+1}) - V(t_k): <= 0 up to the integration error


_simulator: ElasticSimulator | None = None


def simulator() -> ElasticSimulator:
    """The lambdified 2R elastic robot without gravity (built once)."""
    global _simulator
    if _simulator is None:
        _simulator = ElasticSimulator(planar_2r_elastic())
    return _simulator


def compute(K_P: float, K_D: float, K: float, theta_d1: float, theta_d2: float,
            horizon: float = PANEL_HORIZON) -> PanelResult:
    """Simulate from rest at q = theta = 0 with K_P I, K_D I, K I and theta_d; settling time of max |q_i - theta_di|, |theta_i - theta_di|."""
    values = {**LINKS, "k1": K, "k2": K, "B_m1": ELASTIC["B_m1"], "B_m2": ELASTIC["B_m2"]}
    loop = simulator().closed_loop(values, K_P, K_D, [theta_d1, theta_d2])
    trajectory = simulate(loop, np.zeros(8), horizon, n_points=401, rtol=1e-6, atol=1e-8, method="LSODA")
    step = float(np.max(np.abs([theta_d1, theta_d2])))
    band = SETTLING_BAND * step if step > 0 else 1e-3
    return PanelResult(trajectory, settling_time(trajectory.t, trajectory.error(), band), band,
                       float(np.diff(trajectory.V).max()))


def draw(fig, result: PanelResult):
    fig.clear()
    tr = result.trajectory
    ax, ax_V = fig.subplots(2, 1, sharex=True, gridspec_kw=dict(height_ratios=[2, 1]))
    colors = ("#1f4e79", "#b03a2e")
    for i, color in enumerate(colors):
        ax.plot(tr.t, tr.q[:, i], color=color, label=f"$q_{i + 1}$")
        ax.plot(tr.t, tr.theta[:, i], color=color, ls="--", label=rf"$\theta_{i + 1}$")
        ax.axhline(tr.loop.theta_d[i], color=color, ls=":", lw=1)
    if math.isfinite(result.settling):
        ax.axvline(result.settling, color="0.4", lw=1)
        ax_V.axvline(result.settling, color="0.4", lw=1)
    ax.set_ylabel("rad")
    ax.legend(ncol=4, fontsize=8, loc="lower right")
    ax_V.semilogy(tr.t, np.maximum(tr.V, 1e-12), color="k")
    ax_V.set_ylabel("$V(t)$")
    ax_V.set_xlabel("t [s]")
    fig.tight_layout()


def readout(result: PanelResult) -> str:
    tr = result.trajectory
    settled = (f"settling time (band {result.band:.3f} rad): <b>{result.settling:.2f} s</b>"
               if math.isfinite(result.settling) else f"not settled within {tr.t[-1]:.0f} s")
    monotone = "non-increasing" if result.V_increase <= 1e-9 * max(tr.V[0], 1.0) else f"increased by {result.V_increase:.2e}"
    return (f"{settled}; final error {tr.error()[-1]:.2e} rad; "
            f"V: {tr.V[0]:.3f} &rarr; {tr.V[-1]:.2e} J, {monotone}")


def build_panel() -> Panel:
    slider = lambda value, lo, hi, step, text: widgets.FloatSlider(  # noqa: E731
        value=value, min=lo, max=hi, step=step, description=text, continuous_update=False, readout_format=".2f")
    controls = {
        "K_P": slider(20.0, 1.0, 100.0, 1.0, "K_P"),
        "K_D": slider(4.0, 0.2, 20.0, 0.2, "K_D"),
        "K": slider(50.0, 5.0, 500.0, 5.0, "K"),
        "theta_d1": slider(math.pi / 4, -math.pi, math.pi, 0.05, "θ_d1"),
        "theta_d2": slider(-math.pi / 6, -math.pi, math.pi, 0.05, "θ_d2"),
    }
    return Panel(controls, compute, draw, readout, figsize=(6.5, 4.5))
