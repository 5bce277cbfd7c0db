"""The ex13 notebook's slider panel: noise, joint 2's amplitude and frequency, the number of samples ->
the rank, the condition number and the error of the least-squares estimate.

The robot is the worked instance's (ex13 seed ``SEED``, a 2R arm in a vertical plane with viscous
friction), joint 1 follows trajectory A of that instance, joint 2 the sine q2(t) = A2 sin(w2 t) about
the stretched arm q2 = 0, so that **A2 = 0 is not exciting**: joint 2 at rest at q2 = 0 leaves
a1 + 2 a2 and a2 + a3 only (and F_v2 unseen). The N samples are t_k = k T / N, k = 1..N, over
``WINDOW`` seconds; the torques are Pinocchio's (``identification.solve``, eq. (5) there) with the
noise sigma w, w drawn from the same seeded generator on every move (so the noise keeps its pattern and
scales with sigma). ``compute`` runs numpy and Pinocchio only (a lambdified Y, one SVD): a few ms.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np
import sympy as sp

from helpers.estimation import identification as idn
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 0
WINDOW = 10.0                       # [s] the samples are spread over [0, WINDOW]
NOISE_SEED = 13
SIGMA_RANGE = (0.0, 0.5, 0.01)      # N m: min, max, step
AMPLITUDE_RANGE = (0.0, 1.5, 0.05)  # rad
OMEGA_RANGE = (0.2, 4.0, 0.05)      # rad/s
SAMPLES_RANGE = (3, 200, 1)
DENSE = 300


def derivation(kind: str = "2R_vertical", friction: bool = True) -> dict:
    """The regressor derived step by step (sympy, once; never in the callback).

    1. tau = M(q) qdd + c(q, qd) + g(q) + F_v qd from the Lagrangian model of the DH robot (the library's
       ``symbolic_regressor(...).tau``), expanded with cos(q1 + q2) = c1 c2 - s1 s2 and sin^2 = 1 - cos^2;
    2. each tau_i collected on its monomials f in (cos q_i, sin q_i, qd, qdd): tau_i = sum_f p_f(params) f;
    3. each p_f solved (here, by ``sympy.solve``) as a combination sum_j k_j a_j of the coefficients a,
       identically in the physical parameters, which puts k_j f into Y_ij;
    4. Y a - tau expanded to zero, and Y against the library's.

    Returns {"tau": ..., "a": ..., "terms": [(i, f, p_f, {a_j: k_j})], "Y": ..., "residual": ..., "same_as_library": bool}.
    """
    sym = idn.symbolic_regressor(kind, friction)
    q = sym.q
    unit = {sp.sin(x)**2: 1 - sp.cos(x)**2 for x in q}  # sin^2 + cos^2 = 1: the form is then unique
    tau = sym.tau.applyfunc(lambda e: sp.expand(sp.expand(sp.expand_trig(e)).subs(unit)))
    a = list(sym.a)
    names = sp.symbols(f"a1:{len(a) + 1}")
    trig = [f(x) for x in q for f in (sp.cos, sp.sin)]
    gens = (*trig, *sym.qd, *sym.qdd)
    terms, Y = [], sp.zeros(len(q), len(a))
    k = sp.symbols(f"k1:{len(a) + 1}")
    for i in range(len(q)):
        for monomial, p_f in sp.Poly(tau[i], *gens).terms():
            f = sp.Mul(*(g**e for g, e in zip(gens, monomial)))
            difference = sp.expand(p_f - sum(kj * aj for kj, aj in zip(k, a)))
            solution = sp.solve(sp.Poly(difference, *sym.params).coeffs(), k, dict=True)[0]
            combination = {names[j]: solution.get(k[j], 0) for j in range(len(a))}
            combination = {n: v for n, v in combination.items() if v != 0}
            for j, n in enumerate(names):
                Y[i, j] += combination.get(n, 0) * f
            terms.append((i + 1, f, p_f, combination))
    Y = Y.applyfunc(lambda e: sp.factor_terms(sp.trigsimp(e)))
    residual = (Y * sp.Matrix(a) - sym.tau).applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))
    same = (Y - sym.Y).applyfunc(lambda e: sp.simplify(sp.expand_trig(e))) == sp.zeros(*Y.shape)
    return {"tau": sym.tau, "a": dict(zip(names, a)), "terms": terms, "Y": Y, "residual": residual,
            "same_as_library": bool(same)}


@dataclass(frozen=True)
class Setup:
    """The robot and joint 1's motion of the panel (from a variant's data)."""

    robot: idn.Robot
    B1: float
    A1: float
    w1: float

    @classmethod
    def from_data(cls, data: dict) -> "Setup":
        if data["joints"] != 2:
            raise ValueError("the panel needs a 2R variant (joint 2's sliders)")
        gen = data["generated_from"]
        robot = idn.Robot(data["robot"], tuple(gen["masses"]), tuple(gen["com_distances"]), tuple(gen["inertias"]),
                          tuple(gen["link_lengths"]), data["g0"] or 9.81, bool(data["friction"]),
                          tuple(gen["F_v"]) if data["friction"] else None)
        tr = data["trajectory_A"]
        return cls(robot, float(tr["B"][0]), float(tr["A"][0]), float(tr["omega"][0]))

    def trajectory(self, A2: float, w2: float) -> idn.Trajectory:
        return idn.Trajectory((self.B1, 0.0), (self.A1, A2), (self.w1, w2))


@dataclass
class Result:
    t: np.ndarray               # the sample times
    tau: np.ndarray             # N x 2, measured (Pinocchio + noise)
    t_dense: np.ndarray
    tau_fit: np.ndarray         # DENSE x 2, Y(t) ahat along the trajectory
    tau_true: np.ndarray        # DENSE x 2, Y(t) a (noise-free model)
    singular_values: np.ndarray
    tolerance: float
    rank: int
    p: int
    kappa: float
    a_hat: np.ndarray
    a_true: np.ndarray
    relative_error: np.ndarray  # |ahat_j - a_j| / |a_j|
    relative_std: np.ndarray    # sigma sqrt(diag (Ybar^T Ybar)^-1)_j / |a_j| (0 without noise; inf when rank deficient)
    lost: tuple[tuple[tuple[str, ...], tuple], ...]  # (coefficients, causes) of each null direction
    sigma: float
    A2: float
    w2: float
    N: int


def compute(setup: Setup, sigma: float, A2: float, w2: float, N: int) -> Result:
    """Sample, generate the torques, fit (numpy and Pinocchio only: no sympy)."""
    N = int(N)
    if N < 1:
        raise ValueError(f"N must be at least 1 sample, got {N}")
    tr = setup.trajectory(A2, w2)
    t = WINDOW * np.arange(1, N + 1) / N
    res = idn.solve(setup.robot, tr, t, sigma, np.random.default_rng(NOISE_SEED))
    reg = setup.robot.regressor
    t_dense = np.linspace(0.0, WINDOW, DENSE)
    Y_dense = reg.stacked(*tr.sample(t_dense))
    tau_fit = (Y_dense @ res.a_hat).reshape(DENSE, 2)
    tau_true = (Y_dense @ res.a_true).reshape(DENSE, 2)
    rel = np.abs(res.error) / np.abs(res.a_true)
    std = (idn.standard_deviations(res.Y_bar, sigma) / np.abs(res.a_true) if res.rank.rank == reg.p
           else np.full(reg.p, math.inf))
    return Result(t, res.tau_bar.reshape(N, 2), t_dense, tau_fit, tau_true, res.rank.singular_values,
                  res.rank.tolerance, res.rank.rank, reg.p, res.rank.condition_number, res.a_hat, res.a_true, rel, std,
                  tuple((d.coefficients, d.causes) for d in res.excitation.directions), float(sigma), float(A2), float(w2), N)


def _build(fig, r: Result) -> dict:
    ax1, ax2, ax_s = fig.subplots(3, 1, gridspec_kw=dict(height_ratios=(1, 1, 0.9)))
    out = dict(axes=(ax1, ax2, ax_s))
    for i, ax in enumerate((ax1, ax2)):
        (out[f"true{i}"],) = ax.plot([], [], color="0.6", lw=3, alpha=0.6, label="$Y a$ (true)")
        (out[f"fit{i}"],) = ax.plot([], [], color="#1f4e79", lw=1.5, label=r"$Y\hat a$ (identified)")
        (out[f"meas{i}"],) = ax.plot([], [], "o", color="#c0392b", ms=3, label=r"measured $\tau$")
        for key in ("true", "fit", "meas"):
            out[f"{key}{i}"].set_animated(True)
        ax.set_ylabel(f"$\\tau_{i + 1}$ [N m]")
        ax.set_xlim(0.0, WINDOW)
        ax.grid(alpha=0.3)
    ax1.legend(fontsize=7, loc="upper right", ncol=3)
    ax2.set_xlabel("t [s]")
    (out["sv"],) = ax_s.plot([], [], "s", color="#117a65", ms=6)
    (out["tol"],) = ax_s.plot([], [], ls="--", color="#b03a2e", lw=1)
    out["sv"].set_animated(True)
    out["tol"].set_animated(True)
    ax_s.set_yscale("log")
    ax_s.set_ylim(1e-17, 1e4)
    ax_s.set_xlim(0.5, r.p + 0.5)
    ax_s.set_xticks(range(1, r.p + 1))
    ax_s.set_xlabel("index j")
    ax_s.set_ylabel(r"$\sigma_j(\bar Y)$")
    ax_s.grid(alpha=0.3)
    fig.tight_layout()
    return out


def _limits(r: Result, i: int) -> tuple[float, float]:
    """Symmetric limits on a 1-2-5 ladder (``stepped``), so that the kept picture of the axes serves many moves."""
    lim = stepped(1.1 * max(float(np.abs(r.tau_true[:, i]).max()), float(np.abs(r.tau[:, i]).max()), 1e-3))
    return -lim, lim


def _update(a: dict, r: Result) -> None:
    ax1, ax2, _ = a["axes"]
    for i, ax in enumerate((ax1, ax2)):
        a[f"true{i}"].set_data(r.t_dense, r.tau_true[:, i])
        a[f"fit{i}"].set_data(r.t_dense, r.tau_fit[:, i])
        a[f"meas{i}"].set_data(r.t, r.tau[:, i])
        ax.set_ylim(*_limits(r, i))
    sv = np.maximum(r.singular_values, 1e-17)
    a["sv"].set_data(np.arange(1, sv.size + 1), sv)
    a["tol"].set_data([0.5, r.p + 0.5], [r.tolerance] * 2)


draw = persistent_draw(_build, _update)


def readout(r: Result) -> str:
    kappa = "&infin;" if math.isinf(r.kappa) else f"{r.kappa:.1f}"
    text = (f"N = {r.N} samples ({2 * r.N} equations), rank <b>{r.rank}</b> of p = {r.p}, "
            f"&kappa;(Y&#772;) = <b>{kappa}</b>")
    if r.rank == r.p:
        worst = int(np.argmax(r.relative_error))
        text += (f"; largest relative error of &acirc;: <b>{100 * r.relative_error[worst]:.2f} %</b> "
                 f"(a<sub>{worst + 1}</sub>; its standard deviation {100 * r.relative_std[worst]:.2f} %)")
    else:
        text += "; <b>not exciting</b>: " + "; ".join(lost_text(names, causes) for names, causes in r.lost)
    return text


def cause_text(cause: tuple) -> str:
    if cause[0] == "rest":
        return f"joint {cause[1]} at rest at q<sub>{cause[1]}</sub> = {cause[2]:.3g}"
    if cause[0] == "constant_velocity":
        return f"q&#776;<sub>{cause[1]}</sub> = 0"
    return "too few or repeated samples"


def lost_text(names: tuple[str, ...], causes: tuple) -> str:
    """One null direction in a few words: which coefficients, and why (``NullDirection.causes``)."""
    what = (f"{names[0]} unseen" if len(names) == 1 else f"{', '.join(names)} only in a combination")
    return f"{what} ({', '.join(cause_text(c) for c in causes)})"


def picture_alt(r: Result) -> str:
    state = ("every coefficient identified" if r.rank == r.p
             else f"rank {r.rank} of {r.p}, {r.p - r.rank} singular value(s) at rounding level")
    return (f"Top two plots: the torques of joints 1 and 2 along the trajectory (q2 amplitude {r.A2:g} rad, frequency "
            f"{r.w2:g} rad/s), the {r.N} measured samples (noise {r.sigma:g} N m) as dots, the identified model's "
            f"torque and the true one as curves; bottom: the singular values of the stacked regressor on a log "
            f"scale with the rank tolerance dashed: {state}.")


def _slider(cls, description: str, value, bounds, fmt: str):
    lo, hi, step = bounds
    value = min(max(round((value - lo) / step) * step + lo, lo), hi)
    return cls(value=value, min=lo, max=hi, step=step, description=description, readout_format=fmt,
               style={"description_width": "initial"}, layout=widgets.Layout(width="330px"))


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a 2R variant's data (default: ex13 seed 0), joint 2's sliders at an exciting start."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex13", SEED).data
    setup = Setup.from_data(data)
    tr = data["trajectory_A"]
    controls = {"sigma": _slider(widgets.FloatSlider, "noise σ [N m]", 0.02, SIGMA_RANGE, ".2f"),
                "A2": _slider(widgets.FloatSlider, "amplitude of q2 [rad]", float(tr["A"][1]), AMPLITUDE_RANGE, ".2f"),
                "w2": _slider(widgets.FloatSlider, "frequency of q2 [rad/s]", float(tr["omega"][1]), OMEGA_RANGE, ".2f"),
                "N": _slider(widgets.IntSlider, "samples N", 20, SAMPLES_RANGE, "d")}
    return Panel(controls, lambda sigma, A2, w2, N: compute(setup, sigma, A2, w2, N), draw, readout,
                 figsize=(6.0, 5.4), alt=picture_alt)


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex13 ``seed``: the draws as ``variant.run`` makes them (redrawn while
    rejected), solved by the family, and the verified variant of ``generate`` (which the tests compare)."""
    from helpers.exercises import generate
    from helpers.exercises import identification as F
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex13", seed)
