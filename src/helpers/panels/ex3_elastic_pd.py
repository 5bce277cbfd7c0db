"""The panel of ``notebooks/ex3_elastic_pd.ipynb``: K_P, K_D, the joint stiffness K and theta_d -> a short simulation of motor PD.

``compute`` runs only lambdified numbers (``ElasticSimulator``, built once); ``draw`` plots q, theta
and V(t); ``readout`` gives the settling time. Every gain is a scalar times the identity.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import ipywidgets as widgets
import numpy as np
from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator

from helpers.robots.elastic import planar_2r_elastic
from helpers.control.elastic_sim import ElasticSimulator, Trajectory, settling_time, simulate, simulate_lsoda
from helpers.exams.june2024.ex3 import ELASTIC, LINKS
from helpers.ui.panel import Panel, persistent_draw, stepped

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
            horizon: float = PANEL_HORIZON, fast: bool = True) -> PanelResult:
    """Simulate from rest at q = theta = 0 with K_P I, K_D I, K I and theta_d; settling time of max |q_i - theta_di|, |theta_i - theta_di|.

    LSODA at rtol 1e-6, atol 1e-8 on 401 samples; ``fast`` (the panel's path) uses the compiled field and
    exact Jacobian (``simulate_lsoda``) and keeps the last results by slider values, ``fast=False`` is
    ``solve_ivp`` with the lambdified field (the reference the fast path is tested against).
    """
    args = tuple(float(v) for v in (K_P, K_D, K, theta_d1, theta_d2, horizon))
    trajectory = _fast_trajectory(*args) if fast else _trajectory(*args, fast=False)
    step = float(np.max(np.abs([theta_d1, theta_d2])))
    band = SETTLING_BAND * step if step > 0 else 1e-3
    return PanelResult(trajectory, settling_time(trajectory.t, trajectory.error(), band), band,
                       float(np.diff(trajectory.V).max()))


def _trajectory(K_P, K_D, K, theta_d1, theta_d2, horizon, fast: bool) -> Trajectory:
    values = {**LINKS, "k1": K, "k2": K, "B_m1": ELASTIC["B_m1"], "B_m2": ELASTIC["B_m2"]}
    loop = simulator().closed_loop(values, K_P, K_D, [theta_d1, theta_d2])
    if fast:
        return simulate_lsoda(loop, np.zeros(8), horizon, n_points=401, rtol=1e-6, atol=1e-8)
    return simulate(loop, np.zeros(8), horizon, n_points=401, rtol=1e-6, atol=1e-8, method="LSODA")


@lru_cache(maxsize=256)
def _fast_trajectory(K_P, K_D, K, theta_d1, theta_d2, horizon) -> Trajectory:
    return _trajectory(K_P, K_D, K, theta_d1, theta_d2, horizon, fast=True)


COLORS = ("#1f4e79", "#b03a2e")
LADDER = (1.0, 2.0, 5.0)  # the rad axis ends at one of these times 10^k
V_RANGE = (1e-12, 1e4)  # J, the V axis


def _build(fig, result: PanelResult) -> dict:
    """The two axes (q, theta against theta_d; V on a log scale), their lines and the layout, made once."""
    ax, ax_V = fig.subplots(2, 1, sharex=True, gridspec_kw=dict(height_ratios=[2, 1]))
    lines = dict(q=[], theta=[], theta_d=[])
    for i, color in enumerate(COLORS):
        lines["q"].append(ax.plot([], [], color=color, label=f"$q_{i + 1}$")[0])
        lines["theta"].append(ax.plot([], [], color=color, ls="--", label=rf"$\theta_{i + 1}$")[0])
        lines["theta_d"].append(ax.axhline(0.0, color=color, ls=":", lw=1))
    (V,) = ax_V.semilogy([], [], color="k")
    settling = [a.axvline(0.0, color="0.4", lw=1) for a in (ax, ax_V)]
    for artist in (*lines["q"], *lines["theta"], *lines["theta_d"], V, *settling):
        artist.set_animated(True)  # drawn over the kept axes (see Panel.render_png)
    ax.set_xlim(0.0, result.trajectory.t[-1])
    ax.xaxis.set_major_locator(MaxNLocator(5, steps=[1, 2, 2.5, 5, 10]))
    ax.yaxis.set_major_locator(MaxNLocator(5, steps=[1, 2, 2.5, 5, 10]))
    ax_V.yaxis.set_major_locator(LogLocator(numticks=5))
    ax_V.yaxis.set_minor_locator(NullLocator())
    ax.set_ylabel("rad")
    legend = dict(ncol=4, fontsize=8, loc="lower right", frameon=False, borderaxespad=0.2)
    ax.legend(bbox_to_anchor=(1.0, 1.0), **legend)  # in the axes for the layout
    ax_V.set_ylabel("$V(t)$")
    ax_V.set_xlabel("t [s]")
    ax.set_ylim(-1.0, 1.0)
    ax_V.set_ylim(*V_RANGE)
    fig.tight_layout()
    # then the same legend in the figure, at the same place: it is drawn once with the figure's kept
    # background, not again (7 ms of its mathtext) whenever the rad axis gets new limits
    handles, labels = ax.get_legend_handles_labels()
    ax.get_legend().remove()
    top_right = ax.get_position()
    fig.legend(handles, labels, bbox_to_anchor=(top_right.x1, top_right.y1), bbox_transform=fig.transFigure, **legend)
    return dict(axes=(ax, ax_V), V=V, settling=settling, **lines)


def _update(artists: dict, result: PanelResult) -> None:
    """New data on the lines; limits in steps (``stepped``) so that the kept axes serve many updates."""
    tr = result.trajectory
    for i in range(2):
        artists["q"][i].set_data(tr.t, tr.q[:, i])
        artists["theta"][i].set_data(tr.t, tr.theta[:, i])
        artists["theta_d"][i].set_ydata([tr.loop.theta_d[i]] * 2)
    V = np.maximum(tr.V, V_RANGE[0])
    artists["V"].set_data(tr.t, V)
    for line in artists["settling"]:
        line.set_visible(math.isfinite(result.settling))
        if math.isfinite(result.settling):
            line.set_xdata([result.settling] * 2)
    ax, ax_V = artists["axes"]
    values = np.concatenate([tr.q.ravel(), tr.theta.ravel(), tr.loop.theta_d])
    top = stepped(1.05 * max(values.max(), 0.05), LADDER)
    bottom = stepped(1.05 * max(-values.min(), 0.05, 0.2 * top), LADDER)  # at least a fifth of the top: no tiny steps near 0
    ax.set_ylim(-bottom, top)
    # V on fixed decades: from the 1e-12 floor of the plot to above the largest V(0) of the sliders
    # (1/2 K_P |theta_d|^2 <= 1/2 100 (2 pi^2) < 1e3), so that decays compare across slider values
    ax_V.set_ylim(V_RANGE[0], max(V_RANGE[1], 10.0 ** np.ceil(np.log10(V.max()))))


draw = persistent_draw(_build, _update)


def readout(result: PanelResult) -> str:
    tr = result.trajectory
    settled = (f"settling time (band {result.band:.3f} rad): <b>{result.settling:.2f} s</b>"
               if math.isfinite(result.settling) else f"not settled within {tr.t[-1]:.0f} s")
    monotone = "non-increasing" if result.V_increase <= 1e-9 * max(tr.V[0], 1.0) else f"increased by {result.V_increase:.2e}"
    return (f"{settled}; final error {tr.error()[-1]:.2e} rad; "
            f"V: {tr.V[0]:.3f} &rarr; {tr.V[-1]:.2e} J, {monotone}")


def picture_alt(result: PanelResult) -> str:
    """What the panel's picture shows, as text (its alt): q, theta and theta_d against t, and V(t) below."""
    tr = result.trajectory
    goal = ", ".join(f"{v:.2f}" for v in tr.loop.theta_d)
    end = ", ".join(f"{v:.2f}" for v in tr.q[-1])
    settled = (f"a vertical line marks the settling time {result.settling:.2f} s"
               if math.isfinite(result.settling) else f"not settled within {tr.t[-1]:.0f} s")
    return (f"Top: link angles q1, q2 (solid) and motor angles theta1, theta2 (dashed) against t from 0 to "
            f"{tr.t[-1]:.0f} s, moving to theta_d = ({goal}) rad (dotted) and ending at q = ({end}) rad; {settled}. "
            f"Bottom: the Lyapunov function V(t) on a log scale, from {tr.V[0]:.3g} to {tr.V[-1]:.2g} J.")


def build_panel() -> Panel:
    slider = lambda value, lo, hi, step, text: widgets.FloatSlider(  # noqa: E731
        value=value, min=lo, max=hi, step=step, description=text, readout_format=".2f")
    controls = {
        "K_P": slider(20.0, 1.0, 100.0, 1.0, "K_P"),
        "K_D": slider(4.0, 0.2, 20.0, 0.2, "K_D"),
        "K": slider(50.0, 5.0, 500.0, 5.0, "K"),
        # steps of pi/60 (3 degrees), so that pi/4 and -pi/6 lie on the sliders' grids
        "theta_d1": slider(math.pi / 4, -math.pi, math.pi, math.pi / 60, "θ_d1"),
        "theta_d2": slider(-math.pi / 6, -math.pi, math.pi, math.pi / 60, "θ_d2"),
    }
    return Panel(controls, compute, draw, readout, figsize=(6.5, 4.5), alt=picture_alt)
