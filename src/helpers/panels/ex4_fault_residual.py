"""The panel of ``notebooks/ex4_fault_residual.ipynb``: the gain k1 and the fault (shape, size, onset)
-> the simulated fault run of the June 2024 PR robot and its generalized-momentum residual."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import ipywidgets as widgets
import numpy as np
from matplotlib.ticker import MaxNLocator

from helpers.control.fault_sim import Fault
from helpers.control.residual import residual_scalar_gain
from helpers.exams.june2024.ex4 import first_order_response, momentum_terms, simulate_fault
from helpers.ui.panel import Panel, persistent_draw, stepped


@dataclass(frozen=True)
class FaultView:
    t: np.ndarray
    u_f1: np.ndarray
    r1: np.ndarray
    r2: np.ndarray
    theory: np.ndarray
    k1: float


@lru_cache(maxsize=256)
def _signals(shape: str, size: float, onset: float, fast: bool = True):
    """t, p, beta and u_f1 of the faulty run: fast path (compiled LSODA, vectorized p and beta) or the reference."""
    sim = simulate_fault(Fault(shape, size, onset), fast=fast)
    terms = momentum_terms()
    p, beta = terms.along_vectorized(sim.q, sim.qd, sim.u) if fast else terms.along(sim.q, sim.qd, sim.u)
    return sim.t, p, beta, sim.u_f[:, 0]


def compute(k1: float, size: float, onset: float, shape: str, fast: bool = True) -> FaultView:
    """Simulate (cached per fault) and run the discrete residual with K = k1 I; numbers only.

    ``fast=False`` takes the reference path (``solve_ivp`` DOP853 and the per-sample loops) that
    the fast one is tested against.
    """
    if not (np.isfinite(k1) and k1 > 0):
        raise ValueError(f"k1 must be positive, got {k1}")
    fault = Fault(shape, float(size), float(onset))
    t_, p, beta, u_f1 = _signals(fault.shape, fault.size, fault.onset, fast)
    r = residual_scalar_gain(t_, p, beta, float(k1))
    return FaultView(t_, u_f1, r[:, 0], r[:, 1], first_order_response(fault, float(k1), t_), float(k1))


def _build(fig, view: FaultView) -> dict:
    """Axes for r1 against u_f1 and the theory (top) and r2 (below), the lines and the layout, made once."""
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw=dict(height_ratios=[3, 1]))
    lines = dict(
        u_f1=ax.plot([], [], color="0.4", ls="--", lw=1.5, label="$u_{f1}$ (the fault)")[0],
        r1=ax.plot([], [], color="#b03a2e", lw=2.2, label="$r_1$ (from $q, \\dot q, u$)")[0],
        theory=ax.plot([], [], color="k", ls=":", lw=1.5, label="$\\dot y = k_1(u_{f1} - y)$")[0],
        r2=ax2.plot([], [], color="#1f4e79")[0],
    )
    for line in lines.values():
        line.set_animated(True)  # drawn over the kept axes (see Panel.render_png)
    ax.set_xlim(0.0, view.t[-1])
    ax.xaxis.set_major_locator(MaxNLocator(4, integer=True))  # few ticks: a new force axis renders fast
    ax.yaxis.set_major_locator(MaxNLocator(4, symmetric=True))
    ax.set_ylabel("force [N]")
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=3, fontsize=8, frameon=False, borderaxespad=0.2)
    ax.grid(alpha=0.3)
    ax2.set_ylabel("$r_2$ [Nm]")
    ax2.set_xlabel("t [s]")
    ax2.set_ylim(-0.05, 0.05)
    ax2.grid(alpha=0.3)
    ax.set_ylim(-1.0, 1.0)
    fig.tight_layout()
    return dict(axes=(ax, ax2), **lines)


def _update(artists: dict, view: FaultView) -> None:
    """New data on the lines; the force axis is +-span in steps (``stepped``), so that the kept axes serve many updates."""
    for name in ("u_f1", "r1", "theory", "r2"):
        artists[name].set_data(view.t, getattr(view, name))
    values = np.concatenate([view.u_f1, view.r1, view.theory])
    span = stepped(1.1 * max(np.abs(values).max(), 0.5), steps=(1.0, 3.0, 6.0))
    artists["axes"][0].set_ylim(-span, span)


draw = persistent_draw(_build, _update)


def readout(view: FaultView) -> str:
    return (f"k1 = {view.k1:.0f} 1/s (time constant {1000 / view.k1:.0f} ms): at t = {view.t[-1]:.1f} s, "
            f"u_f1 = {view.u_f1[-1]:.3f} N, r1 = {view.r1[-1]:.3f} N; "
            f"max |r1 - y| = {np.abs(view.r1 - view.theory).max():.1e} N; max |r2| = {np.abs(view.r2).max():.1e} Nm")


def picture_alt(view: FaultView) -> str:
    """What the panel's picture shows, as text (its alt): r1 against the fault u_f1 and the theory, r2 below."""
    return (f"Top: the fault u_f1 (dashed), the residual r1 and the first-order response dy/dt = k1 (u_f1 - y) "
            f"(dotted) against t from 0 to {view.t[-1]:.0f} s; with k1 = {view.k1:.0f} 1/s, r1 reaches "
            f"{view.r1[-1]:.3f} N where u_f1 is {view.u_f1[-1]:.3f} N. Bottom: r2, at most "
            f"{np.abs(view.r2).max():.1e} Nm.")


def build_panel() -> Panel:
    """Sliders for k1, the fault size, onset and shape; r1 plotted against u_f1 (and r2 below)."""
    style = dict(style={"description_width": "initial"})
    controls = {
        "k1": widgets.FloatSlider(value=10.0, min=1.0, max=50.0, step=1.0, description="k1 [1/s]", **style),
        "size": widgets.FloatSlider(value=2.0, min=-5.0, max=5.0, step=0.5, description="fault size [N]", **style),
        "onset": widgets.FloatSlider(value=0.0, min=0.0, max=2.0, step=0.1, description="onset t0 [s]", **style),
        "shape": widgets.Dropdown(options=["step", "ramp", "sinusoid"], value="step", description="shape"),
    }
    return Panel(controls, compute, draw, readout, figsize=(7.0, 4.6), alt=picture_alt)
