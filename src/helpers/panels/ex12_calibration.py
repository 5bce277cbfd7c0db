"""The ex12 notebook's symbolic derivation and slider panel: noise, number of configurations and a held joint 2
-> the rank of the stacked Phi and the calibrated parameters' error.

The instance is ex12 seed ``SEED`` (a 2R arm, lengths and offsets, noise-free), with its true parameters
(which the generator knows and the statement does not). The panel measures the arm at the first m of
``POOL`` fixed configurations (the instance's own first, then fixed pseudo-random ones), joint 2 optionally
held at the instance's first reading, with a fixed standard-normal noise pattern scaled by sigma (so the
picture moves smoothly with the slider). ``compute`` runs the library's Gauss-Newton calibration (a few
``lstsq`` on at most 24 x 4 matrices) and its rank test: numpy only, no sympy, a few ms per move.
"""
from __future__ import annotations

from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np
import sympy as sp

from helpers.estimation import calibration as cal
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 3
POOL = 12                              # the configurations the m slider takes from
SIGMA_RANGE = (0.0, 5.0, 0.1)          # mm: min, max, step
M_RANGE = (1, POOL, 1)
WORKSPACE = 60                         # generic configurations of the prediction error
TOL, MAX_ITER = 1e-10, 15              # Gauss-Newton in the callback: |Dphi| < 1e-10 m or rad, or 15 steps


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex12 ``seed``: the draw as ``variant.run`` makes it (redrawn while
    rejected), solved by the family, and the verified variant of ``generate`` (which the tests compare)."""
    from helpers.exercises import calibration as F
    from helpers.exercises import generate
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex12", seed)


# ---------------------------------------------------------------------------------------------------
# The derivation (sympy, once, in the notebook; never in the callback)
# ---------------------------------------------------------------------------------------------------
def derivation() -> dict:
    """The 2R model p(q; a_1, a_2, dtheta_1, dtheta_2) and its identification Jacobian Phi = dp/dphi by sympy,
    the offset columns rewritten as z x (p - p_{i-1}), and the null space of Phi with q_2 held (symbolic rank)."""
    q1, q2, d1, d2 = sp.symbols("q1 q2 dtheta1 dtheta2", real=True)
    a1, a2 = sp.symbols("a1 a2", positive=True)
    t1, t12 = q1 + d1, q1 + d1 + q2 + d2
    p = sp.Matrix([a1 * sp.cos(t1) + a2 * sp.cos(t12), a1 * sp.sin(t1) + a2 * sp.sin(t12)])
    phi = sp.Matrix([a1, a2, d1, d2])
    Phi = p.jacobian(phi)
    # the offset columns are the 90-degree turn of the arm beyond each joint: z x (p - p_{i-1})
    turn = lambda v: sp.Matrix([-v[1], v[0]])  # noqa: E731
    joint2 = sp.Matrix([a1 * sp.cos(t1), a1 * sp.sin(t1)])
    offsets_are_turns = ((Phi[:, 2] - turn(p)).expand() == sp.zeros(2, 1)
                         and (Phi[:, 3] - turn(p - joint2)).expand() == sp.zeros(2, 1))
    # structural: the base rotation beta enters as beta + dtheta_1, so its column equals dtheta_1's
    beta = sp.Symbol("beta", real=True)
    p_beta = p.subs(q1, q1 + beta)
    beta_column_is_dtheta1 = (p_beta.diff(beta) - p_beta.diff(d1)).expand() == sp.zeros(2, 1)
    # poor data: q2 held at gamma, the stacked Phi over any q1 has rank 2 (two columns per Fourier mode of q1)
    return {"p": p, "phi": phi, "Phi": Phi, "offsets_are_turns": bool(offsets_are_turns),
            "beta_column_is_dtheta1": bool(beta_column_is_dtheta1), "symbols": (q1, q2, a1, a2, d1, d2)}


def held_factor() -> dict:
    """Why holding joint 2 drops the rank to 2: Phi(q) = R(theta_1) C with R the rotation by theta_1 = q_1 +
    dtheta_1 and C = R(theta_1)^T Phi a 2 x 4 matrix free of q_1 (sympy), so the stacked Phi of any data with
    the same q_2 is [R(theta_1^(1)); R(theta_1^(2)); ...] C, of rank at most rank C = 2."""
    d = derivation()
    q1, q2, a1, a2, d1, d2 = d["symbols"]
    th, psi = sp.symbols("theta1 psi", real=True)     # theta_1 = q_1 + dtheta_1, psi = q_2 + dtheta_2
    Phi = d["Phi"].subs({q1: th - d1, q2: psi - d2}).applyfunc(sp.expand_trig)
    R = sp.Matrix([[sp.cos(th), -sp.sin(th)], [sp.sin(th), sp.cos(th)]])
    C = (R.T * Phi).applyfunc(lambda e: sp.expand(sp.expand(e).subs(sp.sin(th) ** 2, 1 - sp.cos(th) ** 2)))
    C = C.applyfunc(lambda e: sp.factor_terms(e)).subs(psi, q2 + d2)
    return {"C": C, "C_free_of_q1": not ({q1, th} & C.free_symbols), "rank_C": C.rank()}


# ---------------------------------------------------------------------------------------------------
# The panel
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Instance:
    """The arm of the panel: its setup, nominal and true parameters, the configuration pool, the noise pattern."""

    setup: cal.Setup
    phi_nom: np.ndarray
    phi_true: np.ndarray
    pool: np.ndarray            # POOL x n, the instance's configurations first
    noise: np.ndarray           # POOL x 2 standard normal
    workspace: np.ndarray       # WORKSPACE x n generic configurations

    @classmethod
    def from_params(cls, params) -> "Instance":
        rng = np.random.default_rng(1212)
        extra = np.round(cal.configurations(rng, POOL - params.m, params.n), 2)
        pool = np.vstack([np.array(params.Q), extra])
        noise = np.random.default_rng(12).standard_normal((POOL, 2))
        workspace = cal.configurations(np.random.default_rng(60), WORKSPACE, params.n)
        return cls(params.setup, params.phi_nom, np.array(params.phi_true), pool, noise, workspace)


@dataclass
class Result:
    instance: Instance
    Q: np.ndarray
    y: np.ndarray
    nominal: np.ndarray          # p(Q; phi_nom)
    calibrated: np.ndarray       # p(Q; phi_est)
    phi: np.ndarray
    rank: int
    unidentifiable: tuple[str, ...]
    residual_before: float
    residual_after: float
    parameter_error: float       # max |phi_est - phi_true| (identifiable part of the structural direction)
    workspace_error: float       # max |p(q; phi_est) - p(q; phi_true)| over generic q [m]
    sigma: float
    hold: bool


def compute(inst: Instance, sigma_mm: float, m: int, hold: bool) -> Result:
    """Measure at the first m configurations (joint 2 held if asked), calibrate by Gauss-Newton, test the rank."""
    m = int(m)
    if not 1 <= m <= POOL:
        raise ValueError(f"m must be between 1 and {POOL}, got {m}")
    if sigma_mm < 0:
        raise ValueError(f"sigma must be >= 0, got {sigma_mm}")
    Q = inst.pool[:m].copy()
    if hold:
        Q[:, 1] = inst.pool[0, 1]
    sigma = sigma_mm / 1000.0
    y = cal.stacked_kinematics(Q, inst.phi_true, inst.setup) + sigma * inst.noise[:m]
    est = cal.calibrate(Q, y, inst.phi_nom, inst.setup, tol=TOL, max_iter=MAX_ITER)
    idf = cal.identifiability(Q, inst.phi_nom, inst.setup)
    err = float(np.abs(cal.identifiable_part(est.phi - inst.phi_true, inst.setup)).max())
    ws = float(np.linalg.norm(cal.stacked_kinematics(inst.workspace, est.phi, inst.setup)
                              - cal.stacked_kinematics(inst.workspace, inst.phi_true, inst.setup), axis=1).max())
    return Result(inst, Q, y, cal.stacked_kinematics(Q, inst.phi_nom, inst.setup),
                  cal.stacked_kinematics(Q, est.phi, inst.setup), est.phi, idf.rank, idf.names,
                  est.residual_norms[0], est.residual_norms[-1], err, ws, sigma, bool(hold))


def _build(fig, r: Result) -> dict:
    ax, ax_e = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.25, 1]})
    reach = float(r.instance.phi_nom[:r.instance.setup.n].sum()) * 1.1
    (residual,) = ax.plot([], [], color="#c0392b", lw=1.0, label="residual before")
    (nominal,) = ax.plot([], [], "o", ms=6, mfc="none", mec="#566573", ls="none", label="nominal model")
    (measured,) = ax.plot([], [], "x", ms=7, mew=2, color="#c0392b", ls="none", label="measured")
    (calibrated,) = ax.plot([], [], "+", ms=10, mew=2, color="#117a65", ls="none", label="calibrated model")
    ax.plot([0], [0], "s", color="k", ms=5)
    ax.set(xlim=(-reach, reach), ylim=(-reach, reach), xlabel="$x$ [m]", ylabel="$y$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, loc="lower left")
    names = [cal_tex(x) for x in r.instance.setup.names]
    x = np.arange(len(names))
    before = ax_e.bar(x - 0.2, np.zeros(len(names)), 0.4, color="#aab7b8", label="nominal − true")
    after = ax_e.bar(x + 0.2, np.zeros(len(names)), 0.4, color="#117a65", label="calibrated − true")
    ax_e.axhline(0.0, color="k", lw=0.8)
    ax_e.set_xticks(x, names)
    ax_e.set_ylabel("parameter error [m, rad]")
    ax_e.grid(alpha=0.3, axis="y")
    ax_e.legend(fontsize=6, loc="upper right")
    for artist in (residual, nominal, measured, calibrated, *before, *after):
        artist.set_animated(True)
    fig.tight_layout()
    return dict(axes=(ax, ax_e), residual=residual, nominal=nominal, measured=measured, calibrated=calibrated,
                before=before, after=after)


def cal_tex(name: str) -> str:
    return {"beta": r"$\beta$"}.get(name, "$" + name.replace("dtheta", r"\delta\theta") + "$")


def _update(a: dict, r: Result) -> None:
    segs = np.full((3 * len(r.y), 2), np.nan)
    segs[0::3], segs[1::3] = r.nominal, r.y
    a["residual"].set_data(segs[:, 0], segs[:, 1])
    a["nominal"].set_data(r.nominal[:, 0], r.nominal[:, 1])
    a["measured"].set_data(r.y[:, 0], r.y[:, 1])
    a["calibrated"].set_data(r.calibrated[:, 0], r.calibrated[:, 1])
    before = r.instance.phi_nom - r.instance.phi_true
    after = cal.identifiable_part(r.phi - r.instance.phi_true, r.instance.setup)
    lim = error_limit(r.instance)   # fixed: the kept background serves every move; larger errors are clipped
    for bar, h in zip(a["before"], before):
        bar.set_height(h)
    for bar, h in zip(a["after"], np.clip(after, -lim, lim)):
        bar.set_height(h)
    a["axes"][1].set_ylim(-lim, lim)


def error_limit(inst: Instance) -> float:
    """The error axis' half-height: twice the nominal parameters' largest error, on a 1-2-5 ladder."""
    return stepped(2.0 * float(np.abs(inst.phi_nom - inst.phi_true).max()) + 1e-12)


draw = persistent_draw(_build, _update)


def readout(r: Result) -> str:
    P = r.instance.setup.size
    rank = f"rank Φ = <b>{r.rank}</b> of {P}"
    if r.rank < P:
        rank += " (unseen: " + "; ".join(r.unidentifiable) + ")"
    return (f"{len(r.Q)} configuration{'s' if len(r.Q) != 1 else ''}{', joint 2 held' if r.hold else ''}, "
            f"σ = {1000 * r.sigma:.1f} mm: {rank}; residual {1000 * r.residual_before:.2f} mm → "
            f"{1000 * r.residual_after:.3f} mm; calibrated parameters' error max |φ − φ<sub>true</sub>| = "
            f"<b>{r.parameter_error:.2e}</b>; position error over the workspace <b>{1000 * r.workspace_error:.2f} mm</b>")


def picture_alt(r: Result) -> str:
    return (f"Left: the measured end-effector positions at {len(r.Q)} configurations"
            f"{' with joint 2 held' if r.hold else ''} (crosses), the nominal model's (circles, joined to them by the "
            f"residuals) and the calibrated model's (plus signs). Right: each parameter's error, nominal and calibrated; "
            f"rank {r.rank} of {r.instance.setup.size}, largest calibrated error {r.parameter_error:.4f} (m or rad), "
            f"position error over the workspace {1000 * r.workspace_error:.2f} mm.")


def build_panel(params=None) -> Panel:
    """The panel for a family draw (default: the instance of ex12 seed ``SEED``)."""
    if params is None:
        params = worked_instance()[0]
    inst = Instance.from_params(params)
    lo, hi, step = SIGMA_RANGE
    controls = {
        "sigma_mm": widgets.FloatSlider(value=lo, min=lo, max=hi, step=step, description="noise σ [mm]",
                                        readout_format=".1f", style={"description_width": "initial"},
                                        layout=widgets.Layout(width="300px")),
        "m": widgets.IntSlider(value=params.m, min=M_RANGE[0], max=M_RANGE[1], step=M_RANGE[2],
                               description="configurations m", style={"description_width": "initial"},
                               layout=widgets.Layout(width="300px")),
        "hold": widgets.Checkbox(value=False, description="hold joint 2"),
    }
    return Panel(controls, lambda sigma_mm, m, hold: compute(inst, sigma_mm, m, hold), draw, readout,
                 figsize=(6.6, 3.3), alt=picture_alt)
