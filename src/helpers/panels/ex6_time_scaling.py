"""The worked instance of notebooks/ex6_time_scaling.ipynb and its slider panel: the duration T against
the torque profiles tau_i(t) and their bounds.

The instance is one draw of family ex6 written out (``EXAMPLE``): an RR arm in a vertical plane on a
cubic rest-to-rest motion. ``compute`` only rescales a(s) and g(s), sampled once
(``control.time_scaling``): tau(s; T) = a(s)/T^2 + g(s), a few microseconds; no sympy runs in a
slider callback.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from helpers.control import time_scaling as ts
from helpers.control.residual import short_terms
from helpers.robots import planar_pair as pair
from helpers.exercises import time_scaling as F
from helpers.robots import checks
from helpers.statements.time_scaling import units_of
from helpers.ui.panel import Panel, persistent_draw

#: m1, m2, l1, l2, d_c1, d_c2, I_c1, I_c2 (kg, m, kg m^2): rods of the links' masses and lengths.
EXAMPLE = F.Params("RR", F.GRAVITY, (4.0, 2.0, 0.8, 0.6, 0.4, 0.3, 0.213, 0.06), (-1.2, 0.4), (0.3, -0.6),
                   "cubic", 0.8, (45.0, 9.0))
T_RANGE = (0.3, 3.0, 0.05)          # the T slider: min, max, step [s]
SAMPLES = 401


@lru_cache(maxsize=4)
def profile(params: F.Params = EXAMPLE) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, a(s), g(s) on ``SAMPLES`` samples (computed once)."""
    s = np.linspace(0.0, 1.0, SAMPLES)
    a, g = ts.torque_terms(F.dynamics(params), params.path, s)
    return s, a, g


@lru_cache(maxsize=4)
def scaling(params: F.Params = EXAMPLE) -> ts.Scaling:
    return F.solve(params).scaling


# ---------------------------------------------------------------------------------------------------
# The worked steps, for the notebook
# ---------------------------------------------------------------------------------------------------
def derivation(params: F.Params = EXAMPLE) -> dict:
    """The symbolic steps: the model's c is quadratic in qd (c(q, qd/T) = c(q, qd)/T^2, checked by sympy),
    and tau(s; T) per joint for the cubic law, with a(s) left as M q'' + c."""
    model = pair.model(params.kinds, params.gravity)
    T = sp.Symbol("T", positive=True)
    scaled = model.c.subs({qd: qd / T for qd in model.qd}, simultaneous=True)
    residue = (scaled - model.c / T**2).applyfunc(sp.expand)
    short = short_terms(model)
    return {"M": short["M"], "c": short["c"], "g": short["g"], "c_scales_as_1/T^2": residue == sp.zeros(2, 1)}


def worked(params: F.Params = EXAMPLE) -> dict:
    """The numbers of the solution (the family's answers) and the durations of the typical mistakes."""
    sol = F.solve(params)
    dyn, path = F.dynamics(params), params.path
    return {"tau(0)": sol.tau_nominal[0], "tau(T/4)": sol.tau_nominal[1], "tau(T/2)": sol.tau_nominal[2],
            "T_i": sol.scaling.T_joint, "s_i": sol.scaling.s_joint, "T*": sol.scaling.T_star,
            "binding joint": sol.scaling.joint + 1, "t*": sol.scaling.t_star, "tau(t*)": sol.scaling.tau_star,
            "T* without gravity (mistake)": ts.duration_without_gravity(dyn, path, params.tau_max)[0],
            "T* solved as if tau = a/T + g (mistake)": ts.duration_linear_in_T(dyn, path, params.tau_max)[0],
            "T* with gravity scaled too (mistake)": ts.duration_scaling_all(dyn, path, params.tau_max)[0]}


def independent_check(params: F.Params = EXAMPLE) -> list:
    """The family's verification of this instance: Pinocchio RNEA, a bisection on T, the bound touched at T*."""
    sol = F.solve(params)
    return F.verify(params, sol)


# ---------------------------------------------------------------------------------------------------
# The panel
# ---------------------------------------------------------------------------------------------------
@dataclass
class PanelResult:
    T: float
    t: np.ndarray                # samples of [0, T]
    tau: np.ndarray              # (samples, 2)
    ratio: np.ndarray            # max_t |tau_i| / tau_max,i per joint
    worst: tuple[int, int]       # (sample, joint) of the largest ratio
    T_star: float
    tau_max: tuple[float, float]

    @property
    def feasible(self) -> bool:
        return bool((self.ratio <= 1 + 1e-12).all())


def compute(T: float, params: F.Params = EXAMPLE) -> PanelResult:
    """tau(t) = a(t/T)/T^2 + g(t/T) on [0, T], the worst ratio to the bounds, and T* (module docstring)."""
    T = checks.positive(T, "T")
    s, a, g = profile(params)
    tau = ts.scaled_torque(a, g, T)
    bounds = np.array(params.tau_max)
    ratios = np.abs(tau) / bounds
    k, i = np.unravel_index(int(np.argmax(ratios)), ratios.shape)
    return PanelResult(T, s * T, tau, ratios.max(axis=0), (int(k), int(i)), scaling(params).T_star, params.tau_max)


COLORS = ("#1f4e79", "#b03a2e")


def _build(fig, result: PanelResult) -> dict:
    axes = tuple(fig.subplots(2, 1, sharex=True))
    lines, marks = [], []
    units = units_of(EXAMPLE.kinds)
    for i, (ax, color) in enumerate(zip(axes, COLORS)):
        lines.append(ax.plot([], [], color=color, label=f"$\\tau_{i + 1}(t)$")[0])
        for sign in (1, -1):
            ax.axhline(sign * result.tau_max[i], color="0.3", ls="--", lw=1)
        marks.append(ax.plot([], [], marker="o", ms=7, color="k", ls="none")[0])
        ax.set_ylabel(f"$\\tau_{i + 1}$ [{units[i]}]")
        bound = result.tau_max[i]
        ax.set_ylim(-2.2 * bound, 2.2 * bound)
        ax.legend(loc="upper right", fontsize=8, frameon=False)
    axes[1].set_xlabel("t [s]")
    axes[0].set_xlim(0.0, T_RANGE[1])
    for artist in (*lines, *marks):
        artist.set_animated(True)
    fig.tight_layout()
    return {"axes": axes, "lines": lines, "marks": marks}


def _update(artists: dict, result: PanelResult) -> None:
    k, worst = result.worst
    for i, (line, mark) in enumerate(zip(artists["lines"], artists["marks"])):
        line.set_data(result.t, result.tau[:, i])
        mark.set_visible(i == worst)
        mark.set_data([result.t[k]], [result.tau[k, i]])
        mark.set_color("#b03a2e" if result.ratio[i] > 1 + 1e-12 else "k")


draw = persistent_draw(_build, _update)


def readout(result: PanelResult) -> str:
    ratios = ", ".join(f"max|τ_{i + 1}|/τ_max,{i + 1} = {r:.3f}" for i, r in enumerate(result.ratio))
    verdict = ("every bound holds" if result.feasible
               else f"joint {result.worst[1] + 1} exceeds its bound at t = {result.t[result.worst[0]]:.3f} s")
    return (f"T = {result.T:.2f} s: {ratios}: <b>{verdict}</b>. Minimum duration T* = {result.T_star:.4f} s "
            f"(T/T* = {result.T / result.T_star:.3f}).")


def picture_alt(result: PanelResult) -> str:
    k, i = result.worst
    return (f"Two plots against t from 0 to {result.T:.2f} s: the torques tau_1(t) (top) and tau_2(t) (bottom) of the "
            f"RR arm for the duration T = {result.T:.2f} s, with their bounds +-{result.tau_max[0]:g} N m and "
            f"+-{result.tau_max[1]:g} N m as dashed lines; a dot marks the largest ratio to a bound, "
            f"{result.ratio[i]:.3f} on joint {i + 1} at t = {result.t[k]:.3f} s "
            f"({'inside' if result.feasible else 'outside'} the bounds).")


def build_panel():
    import ipywidgets as widgets

    lo, hi, step = T_RANGE
    controls = {"T": widgets.FloatSlider(value=EXAMPLE.T, min=lo, max=hi, step=step, description="T [s]",
                                         readout_format=".2f")}
    return Panel(controls, compute, draw, readout, figsize=(6.5, 4.5), alt=picture_alt)
