"""The ex9 notebook's slider panel: w_n, zeta, the mass error (%) and the reference amplitude -> e(t).

The arm of a variant tracks q_d(t) = q_0 + A (1, 1) sin(Omega t) (q_0 the variant's regulation set point,
Omega its check reference's), starting at rest at q_0 - e(0) (e(0) the variant's), so e(0) = e_0 and
ed(0) = A Omega. Two curves per joint:

* the **exact** law: the linear loop (2) of ``control.computed_torque``, whose e(t) is the closed form (4)
  (``error_history``), the same for every A;
* the law with the **wrong mass** of the variant's link (the controller's model with m_hat = (1 + p/100) m):
  a fixed-step RK4 run (``RK4_STEP``) of the 2R written with the coefficients a1 ... a5 (the statement's
  model), true ones for the arm and those of m_hat for the law, in plain floats. 4 s in 200 steps is a few
  ms; the panel test compares it with the library's ``computed_torque_sim.simulate`` (DOP853).

The readout gives K_P, K_D, the damping regime, the largest |e_i| over the last second of each run and the
steady error of regulation (A = 0) from the library's root finder (``computed_torque_sim.steady_error``).
``compute`` never runs sympy; ``symbolic_error_dynamics`` (the notebook's derivation) does, once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np
import sympy as sp

from helpers.control import computed_torque as ct
from helpers.control import computed_torque_sim as cs
from helpers.robots import two_link
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 9
HORIZON = 4.0                          # s
RK4_STEP = 0.02                        # s: 200 steps
OMEGA_RANGE = (1.0, 15.0, 0.5)         # rad/s: min, max, step
ZETA_RANGE = (0.1, 2.0, 0.05)
PERCENT_RANGE = (-50.0, 50.0, 5.0)     # % of the link's mass
AMPLITUDE_RANGE = (0.0, 0.5, 0.05)     # rad
LOST = 3.0                             # rad: an |e_i| beyond this is no tracking (shown as a message)


@dataclass(frozen=True)
class Setup:
    """What the panel keeps of a variant: the arm's parameter values, the link with the wrong mass, the
    set point q_0, the frequency Omega of the reference and e(0)."""

    values: dict
    link: int
    q_0: tuple[float, float]
    Omega: tuple[float, float]
    e0: tuple[float, float]

    @classmethod
    def from_data(cls, data: dict) -> "Setup":
        values = two_link.parameter_values(data["masses"], data["com_distances"], data["inertias"],
                                           data["link_lengths"], data["g0"])
        return cls(values, int(data["regulation"]["link"]), tuple(data["regulation"]["q_d"]),
                   tuple(data["check_reference"]["Omega"]), tuple(data["transient"]["e0"]))

    def coefficients(self, percent: float = 0.0) -> tuple[float, ...]:
        """a1 ... a5 (the statement's model) of the arm, or of the controller's model with the link's mass
        off by ``percent``: read off the library's lambdified model (no sympy)."""
        values = cs.perturbed_values(self.values, {f"m{self.link}": percent}) if percent else self.values
        return two_link.dynamic_coefficients(values)


def rk4_run(a, a_hat, q_0, A, Omega, K_P, K_D, q_start, qd_start, horizon=HORIZON, step=RK4_STEP):
    """Fixed-step RK4 of the 2R with coefficients ``a`` under the law computed with ``a_hat`` along
    q_d(t) = q_0 + A sin(Omega t) per joint: (t, e) with e of shape (steps + 1, 2). Plain floats."""
    a1, a2, a3, a4, a5 = a
    b1, b2, b3, b4, b5 = a_hat
    r1, r2 = q_0
    A1, A2 = A
    W1, W2 = Omega
    P1, P2 = K_P
    D1, D2 = K_D
    cos, sin = math.cos, math.sin

    def rhs(t, x1, x2, v1, v2):
        s1, s2 = sin(W1 * t), sin(W2 * t)
        e1, e2 = r1 + A1 * s1 - x1, r2 + A2 * s2 - x2
        f1, f2 = A1 * W1 * cos(W1 * t) - v1, A2 * W2 * cos(W2 * t) - v2
        u1 = -A1 * W1 * W1 * s1 + D1 * f1 + P1 * e1
        u2 = -A2 * W2 * W2 * s2 + D2 * f2 + P2 * e2
        c2, sn2, c1, c12 = cos(x2), sin(x2), cos(x1), cos(x1 + x2)
        h1, h2 = -(2 * v1 * v2 + v2 * v2) * sn2, v1 * v1 * sn2
        # the law with a_hat minus the arm's c + g (both with the same trig)
        t1 = (b1 + 2 * b2 * c2) * u1 + (b3 + b2 * c2) * u2 + (b2 - a2) * h1 + (b4 - a4) * c1 + (b5 - a5) * c12
        t2 = (b3 + b2 * c2) * u1 + b3 * u2 + (b2 - a2) * h2 + (b5 - a5) * c12
        m11, m12, m22 = a1 + 2 * a2 * c2, a3 + a2 * c2, a3
        det = m11 * m22 - m12 * m12
        return v1, v2, (m22 * t1 - m12 * t2) / det, (m11 * t2 - m12 * t1) / det

    n = int(round(horizon / step))
    x = [float(q_start[0]), float(q_start[1]), float(qd_start[0]), float(qd_start[1])]
    out = np.empty((n + 1, 4))
    out[0] = x
    h = step
    for k in range(n):
        t = k * h
        k1 = rhs(t, *x)
        k2 = rhs(t + h / 2, *(xi + h / 2 * ki for xi, ki in zip(x, k1)))
        k3 = rhs(t + h / 2, *(xi + h / 2 * ki for xi, ki in zip(x, k2)))
        k4 = rhs(t + h, *(xi + h * ki for xi, ki in zip(x, k3)))
        x = [xi + h / 6 * (p + 2 * q + 2 * r + s) for xi, p, q, r, s in zip(x, k1, k2, k3, k4)]
        out[k + 1] = x
    t = np.linspace(0.0, n * h, n + 1)
    q_d = np.asarray(q_0) + np.asarray(A) * np.sin(np.outer(t, Omega))
    return t, q_d - out[:, :2]


@dataclass
class Response:
    t: np.ndarray
    e_exact: np.ndarray          # (N, 2) closed form (4)
    e_wrong: np.ndarray          # (N, 2) the wrong-mass run
    K_P: np.ndarray
    K_D: np.ndarray
    regime: str
    tail_exact: np.ndarray       # max |e_i| over the last second
    tail_wrong: np.ndarray
    e_ss: np.ndarray | None      # regulation's steady error (None: no rest point near q_0)
    link: int
    percent: float
    amplitude: float


def compute(setup: Setup, omega_n: float, zeta: float, percent: float, amplitude: float,
            a_true: tuple | None = None) -> Response:
    """Both responses (numpy and plain floats; no sympy, no adaptive integration)."""
    K_P, K_D = ct.gains_from_frequency(omega_n, zeta, 2)
    if (K_D <= 0).any():
        raise ValueError("zeta must be > 0: the law needs K_D > 0")
    A = np.full(2, float(amplitude))
    Omega = np.array(setup.Omega)
    e0 = np.array(setup.e0)
    ed0 = A * Omega
    a = a_true or setup.coefficients()
    a_hat = setup.coefficients(percent)
    t, e_wrong = rk4_run(a, a_hat, setup.q_0, A, Omega, K_P, K_D, np.array(setup.q_0) - e0, np.zeros(2))
    if not np.isfinite(e_wrong).all() or np.abs(e_wrong).max() > LOST:
        raise ValueError(f"with m{setup.link} off by {percent:+g} % and these gains the arm loses the reference "
                         f"(|e| beyond {LOST:g} rad): raise ω_n or ζ")
    e_exact, _ = ct.error_history(t, e0, ed0, K_P, K_D)
    tail = t >= t[-1] - 1.0
    try:
        true = ct.ModelTerms.of(two_link.model(), setup.values)
        wrong = ct.ModelTerms.of(two_link.model(), cs.perturbed_values(setup.values, {f"m{setup.link}": percent}))
        e_ss = cs.steady_error(true, wrong, setup.q_0, K_P)
    except ValueError:
        e_ss = None
    return Response(t, e_exact, e_wrong, K_P, K_D, ct.damping_regime(zeta), np.abs(e_exact[tail]).max(axis=0),
                    np.abs(e_wrong[tail]).max(axis=0), e_ss, setup.link, float(percent), float(amplitude))


def _build(fig, r: Response) -> dict:
    axes = tuple(fig.subplots(2, 1, sharex=True))
    lines = {}
    for i, ax in enumerate(axes):
        (lines[f"exact{i}"],) = ax.plot([], [], color="#1f4e79", lw=2, ls="--", label="exact model (closed form)")
        (lines[f"wrong{i}"],) = ax.plot([], [], color="#b03a2e", lw=1.8, label="wrong mass (RK4 run)")
        for line in (lines[f"exact{i}"], lines[f"wrong{i}"]):
            line.set_animated(True)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylabel(f"$e_{i + 1}$ [rad]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[1].set_xlabel("t [s]")
    axes[0].set_xlim(0.0, HORIZON)
    fig.tight_layout()
    return dict(axes=axes, **lines)


def _update(art: dict, r: Response) -> None:
    for i, ax in enumerate(art["axes"]):
        art[f"exact{i}"].set_data(r.t, r.e_exact[:, i])
        art[f"wrong{i}"].set_data(r.t, r.e_wrong[:, i])
        peak = max(float(np.abs(r.e_exact[:, i]).max()), float(np.abs(r.e_wrong[:, i]).max()), 1e-3)
        lim = stepped(1.1 * peak)
        ax.set_ylim(-lim, lim)


draw = persistent_draw(_build, _update)


def readout(r: Response) -> str:
    e_ss = ("no rest point near q<sub>0</sub>" if r.e_ss is None
            else f"({r.e_ss[0]:.4f}, {r.e_ss[1]:.4f}) rad")
    return (f"K<sub>P</sub> = {r.K_P[0]:.2f} 1/s², K<sub>D</sub> = {r.K_D[0]:.2f} 1/s ({r.regime}); "
            f"max |e| over the last second: exact ({r.tail_exact[0]:.1e}, {r.tail_exact[1]:.1e}) rad, "
            f"m<sub>{r.link}</sub> {r.percent:+g} %: <b>({r.tail_wrong[0]:.4f}, {r.tail_wrong[1]:.4f}) rad</b>; "
            f"regulation (A = 0) steady error e<sub>ss</sub> = <b>{e_ss}</b>")


def picture_alt(r: Response) -> str:
    return (f"The tracking errors e1 and e2 against time over {HORIZON:g} s, for the reference amplitude {r.amplitude:g} rad: "
            f"dashed, the exact model's closed-form error, decaying to zero ({r.regime}); solid, the run with the mass of "
            f"link {r.link} off by {r.percent:+g} %, whose error over the last second stays up to "
            f"{r.tail_wrong[0]:.4f} and {r.tail_wrong[1]:.4f} rad.")


def _slider(description: str, value: float, bounds: tuple[float, float, float], fmt: str) -> widgets.FloatSlider:
    lo, hi, step = bounds
    value = min(max(lo + round((value - lo) / step) * step, lo), hi)
    return widgets.FloatSlider(value=round(value, 10), min=lo, max=hi, step=step, description=description,
                               readout_format=fmt, style={"description_width": "initial"},
                               layout=widgets.Layout(width="330px"))


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a variant's data (default: ex9 seed 9), its sliders at joint 1's w_n and zeta, the
    variant's mass error and the amplitude 0.2 rad."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex9", SEED).data
    setup = Setup.from_data(data)
    a_true = setup.coefficients()
    controls = {"omega_n": _slider("ω_n [rad/s]", data["gains"]["omega_n"][0], OMEGA_RANGE, ".1f"),
                "zeta": _slider("ζ", data["gains"]["zeta"][0], ZETA_RANGE, ".2f"),
                "percent": _slider(f"m{setup.link} error [%]", data["regulation"]["percent"], PERCENT_RANGE, ".0f"),
                "amplitude": _slider("amplitude A [rad]", 0.2, AMPLITUDE_RANGE, ".2f")}
    return Panel(controls, lambda omega_n, zeta, percent, amplitude: compute(setup, omega_n, zeta, percent, amplitude,
                                                                             a_true),
                 draw, readout, figsize=(6.0, 4.2), alt=picture_alt)


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex9 ``seed``: the draws as ``variant.run`` makes them (redrawn while
    rejected), solved by the family, and the verified variant of ``generate``."""
    from helpers.exercises import computed_torque as F
    from helpers.exercises import generate
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex9", seed)


def symbolic_error_dynamics() -> dict:
    """The notebook's derivation, with sympy (once): the law substituted into a generic 2-joint model, the
    closed loop it leaves, the gains by matching polynomials, and (4) checked against ``dsolve``.

    Returns {"closed loop": M(qdd - a) with the law's tau, "error dynamics": the loop in e, "gains":
    {K_P, K_D}, "dsolve": e(t) from dsolve (under-damped), "closed form": (4), "difference": their
    simplified difference}."""
    n = 2
    M = sp.Matrix(n, n, lambda i, j: sp.Symbol(f"M{min(i, j) + 1}{max(i, j) + 1}"))
    c, g = sp.Matrix(sp.symbols("c1:3")), sp.Matrix(sp.symbols("g1:3"))
    qdd, qdd_d = sp.Matrix(sp.symbols("qdd1:3")), sp.Matrix(sp.symbols("qdd_d1:3"))
    e, ed = sp.Matrix(sp.symbols("e1:3")), sp.Matrix(sp.symbols("ed1:3"))
    K_P, K_D = sp.diag(*sp.symbols("K_P1:3", positive=True)), sp.diag(*sp.symbols("K_D1:3", positive=True))
    a = qdd_d + K_D * ed + K_P * e
    tau = M * a + c + g
    model = sp.expand(M * qdd + c + g - tau)                   # = M (qdd - a)
    closed_loop = sp.simplify(model - M * (qdd - a))           # zero
    # qdd = a since M is invertible; with edd = qdd_d - qdd:
    edd = qdd_d - a
    error_dynamics = sp.simplify(edd + K_D * ed + K_P * e)     # zero: edd + K_D ed + K_P e = 0
    s, w, z = sp.symbols("s omega_n zeta", positive=True)
    kp, kd = sp.symbols("K_P K_D", positive=True)
    match = sp.Poly(s**2 + kd * s + kp - (s**2 + 2 * z * w * s + w**2), s).all_coeffs()
    gains = sp.solve(match, [kp, kd], dict=True)[0]
    t = sp.Symbol("t", nonnegative=True)
    e0, ed0 = sp.symbols("e_0 edot_0", real=True)
    x = sp.Function("e")
    zeta_under = sp.Rational(1, 2)
    ode = sp.Eq(x(t).diff(t, 2) + 2 * zeta_under * w * x(t).diff(t) + w**2 * x(t), 0)
    solved = sp.dsolve(ode, x(t), ics={x(0): e0, x(t).diff(t).subs(t, 0): ed0}).rhs
    sigma, w_d = zeta_under * w, w * sp.sqrt(1 - zeta_under**2)
    closed_form = sp.exp(-sigma * t) * (e0 * sp.cos(w_d * t) + (ed0 + sigma * e0) * sp.sin(w_d * t) / w_d)
    return {"closed loop": list(closed_loop), "error dynamics": list(error_dynamics), "gains": gains,
            "dsolve": solved, "closed form": closed_form, "difference": sp.simplify(sp.expand(solved - closed_form))}
