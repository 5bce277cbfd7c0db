"""Closed-loop simulation of computed-torque tracking (``control.computed_torque``), exact and with a model error.

**The loop.** The true robot (the *plant*, terms M, c, g) runs under the law (1) computed with the
controller's model (M_hat, c_hat, g_hat, possibly other parameter values):

    tau  = M_hat(q) (qdd_d + K_D ed + K_P e) + c_hat(q, qd) + g_hat(q),       e = q_d - q,
    qdd  = M(q)^{-1} (tau - c(q, qd) - g(q)),                                                 (5)

integrated in x = (q, qd) by scipy's ``solve_ivp`` (DOP853, tight tolerances). With the exact model
(M_hat = M, ...) (5) is the linear loop (2), and e(t) must follow the closed form (4): the
**independent check** ``exact_law_check`` runs the full nonlinear robot with M, c, g from Pinocchio
(``pinocchio_terms``: ``pin.crba``, ``pin.nonLinearEffects`` - ``pin.computeGeneralizedGravity``,
``pin.computeGeneralizedGravity``), which share no code with the Lagrangian model, and measures
max |e_sim(t) - e_(4)(t)| at the sample times.

**Reference.** q_d(t) = q_0 + A sin(w t) per joint (``SinusoidReference``), so qd_d = A w cos(w t),
qdd_d = -A w^2 sin(w t); A = 0 is regulation to the constant q_d = q_0.

**Model error.** With M_hat != M the loop is no longer linear; from (5),

    edd + K_D ed + K_P e = M^{-1} ((M - M_hat) a + (c - c_hat) + (g - g_hat)),   a = qdd_d + K_D ed + K_P e,

a bounded forcing on a tracked trajectory: the error stays bounded but does not vanish
(``TrackingRun.tail_max_error``: max |e_i| over the last part of the run). **Regulation** (q_d
constant, qd_d = qdd_d = 0): at rest (qd = 0, c(q, 0) = c_hat(q, 0) = 0) the law gives
tau = M_hat(q) K_P e + g_hat(q) and the robot needs tau = g(q), so the steady error solves

    M_hat(q_d - e) K_P e + g_hat(q_d - e) - g(q_d - e) = 0,                                   (6)

n nonlinear equations in e (``steady_error``: ``scipy.optimize.root`` from the first-order guess
e = K_P^{-1} M_hat(q_d)^{-1} (g(q_d) - g_hat(q_d))). A mass error on a link that gravity loads gives
e_ss != 0; an error in M alone (g_hat = g) gives e_ss = 0. ``steady_error_check`` compares (6) with
the end of a long simulation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp
from scipy.optimize import root

from helpers.control.computed_torque import ModelTerms, Reference, error_history, frequency_and_damping, tau_unchecked
from helpers.robots import checks
from helpers.robots.pinocchio_model import PinocchioBuilder


# ---------------------------------------------------------------------------------------------------
# The reference, the models
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SinusoidReference:
    """q_d(t) = q_0 + A sin(w t) per joint (A = 0: the constant q_d = q_0); ``omega`` in rad/s."""

    q_0: np.ndarray
    A: np.ndarray | float = 0.0
    omega: np.ndarray | float = 0.0

    def __post_init__(self):
        q_0 = checks.finite_vector(self.q_0, None, "q_0")
        n = q_0.size
        A = checks.finite_vector(np.broadcast_to(np.asarray(self.A, dtype=float), (n,)) if np.ndim(self.A) == 0 else self.A, n, "A")
        w = checks.finite_vector(np.broadcast_to(np.asarray(self.omega, dtype=float), (n,)) if np.ndim(self.omega) == 0
                                 else self.omega, n, "omega")
        if (w < 0).any():
            raise ValueError(f"omega must be >= 0 in every entry, got {w}")
        object.__setattr__(self, "q_0", q_0)
        object.__setattr__(self, "A", A)
        object.__setattr__(self, "omega", w)

    @classmethod
    def constant(cls, q_d) -> "SinusoidReference":
        """Regulation: q_d(t) = q_d, qd_d = qdd_d = 0."""
        return cls(q_d)

    @property
    def n(self) -> int:
        return self.q_0.size

    @property
    def is_constant(self) -> bool:
        return bool(np.all((self.A == 0) | (self.omega == 0)))

    def arrays(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q_d, qd_d, qdd_d at the times t (shape (len(t), n)), unchecked t."""
        t = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
        s, c = np.sin(self.omega * t), np.cos(self.omega * t)
        return self.q_0 + self.A * s, self.A * self.omega * c, -self.A * self.omega**2 * s

    def at(self, t: float) -> Reference:
        """The reference at the time t."""
        q_d, qd_d, qdd_d = self.arrays(checks.finite_number(t, "t"))
        return Reference(q_d[0], qd_d[0], qdd_d[0])


def pinocchio_terms(builder: PinocchioBuilder, values, gravity) -> ModelTerms:
    """M, c, g from Pinocchio for the DH robot of ``builder`` with ``values``, and ``gravity`` the gravity
    acceleration in the base frame (e.g. (0, -9.81, 0) for a vertical plane x0-y0, zeros for none):

        M(q) = pin.crba (symmetrized from its upper triangle),  g(q) = pin.computeGeneralizedGravity,
        c(q, qd) = pin.nonLinearEffects(q, qd) - g(q)."""
    gravity = checks.finite_vector(gravity, 3, "gravity")
    model = builder.model(values)
    model.gravity = pin.Motion(gravity, np.zeros(3))
    data = model.createData()

    def M(q):
        A = np.array(pin.crba(model, data, np.asarray(q, dtype=float)), copy=True)
        return np.triu(A) + np.triu(A, 1).T

    def g(q):
        return np.array(pin.computeGeneralizedGravity(model, data, np.asarray(q, dtype=float)), copy=True)

    def c(q, qd):
        q = np.asarray(q, dtype=float)
        h = np.array(pin.nonLinearEffects(model, data, q, np.asarray(qd, dtype=float)), copy=True)
        return h - g(q)

    return ModelTerms(M, c, g, model.nq)


def perturbed_values(values: dict, percent: dict) -> dict:
    """A copy of the parameter values {symbol or name: number} with some scaled by (1 + p/100):
    ``percent`` = {name: p}, e.g. {"m2": 20} for the estimate m2_hat = 1.2 m2 (an estimated model)."""
    if not isinstance(values, dict):
        raise ValueError(f"values must be a dict {{symbol or name: number}}, got {type(values).__name__}")
    names = {getattr(k, "name", str(k)): k for k in values}
    out = dict(values)
    for name, p in percent.items():
        key = names.get(getattr(name, "name", str(name)))
        if key is None:
            raise ValueError(f"percent: no parameter named {name!r} among {sorted(names)}")
        p = checks.finite_number(p, f"percent[{name}]")
        if p <= -100:
            raise ValueError(f"percent[{name}] must be > -100 (a positive estimate), got {p}")
        out[key] = checks.finite_number(values[key], f"values[{name}]") * (1.0 + p / 100.0)
    return out


# ---------------------------------------------------------------------------------------------------
# The simulation (5)
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrackingRun:
    """A simulated run: times t (N,), q, qd, the reference q_d, qd_d, e = q_d - q, ed, and the law's tau (N, n)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_d: np.ndarray
    qd_d: np.ndarray
    e: np.ndarray
    ed: np.ndarray
    tau: np.ndarray

    @property
    def final_error(self) -> np.ndarray:
        """e at the last sample."""
        return self.e[-1].copy()

    def tail_max_error(self, fraction: float = 0.25) -> np.ndarray:
        """max |e_i(t)| per joint over the last ``fraction`` of the run (the bounded, steady part)."""
        fraction = checks.positive(fraction, "fraction")
        if fraction > 1:
            raise ValueError(f"fraction must be <= 1, got {fraction}")
        start = self.t[-1] - fraction * (self.t[-1] - self.t[0])
        return np.abs(self.e[self.t >= start - 1e-12]).max(axis=0)


def simulate(plant: ModelTerms, law: ModelTerms, reference: SinusoidReference, K_P, K_D, q0, qd0, t_final: float,
             n_points: int = 401, rtol: float = 1e-10, atol: float = 1e-12, method: str = "DOP853") -> TrackingRun:
    """Integrate (5): the robot ``plant`` under the law (1) computed with the model ``law`` (the same terms for
    the exact law), from (q0, qd0) over [0, t_final], sampled at n_points times."""
    n = plant.n
    if law.n != n or reference.n != n:
        raise ValueError(f"law, reference: the plant has {n} joints, the law's model {law.n}, the reference {reference.n}")
    K_P, K_D = checks.positive_vector(K_P, n, "K_P"), checks.positive_vector(K_D, n, "K_D")
    q0, qd0 = checks.finite_vector(q0, n, "q0"), checks.finite_vector(qd0, n, "qd0")
    t_final = checks.positive(t_final, "t_final")
    n_points, rtol, atol = checks.count(n_points, "n_points", minimum=2), checks.positive(rtol, "rtol"), checks.positive(atol, "atol")
    plant.evaluate(q0, qd0), law.evaluate(q0, qd0)  # shapes and a positive definite M at the start, or a ValueError
    q_0, A, w = reference.q_0, reference.A, reference.omega

    def torque(t, q, qd):
        s, co = np.sin(w * t), np.cos(w * t)
        e, ed = q_0 + A * s - q, A * w * co - qd
        return tau_unchecked(np.asarray(law.M(q)), np.asarray(law.c(q, qd)), np.asarray(law.g(q)), e, ed,
                             -A * w * w * s, K_P, K_D)

    def rhs(t, x):
        q, qd = x[:n], x[n:]
        tau = torque(t, q, qd)
        return np.concatenate([qd, np.linalg.solve(plant.M(q), tau - plant.c(q, qd) - plant.g(q))])

    t = np.linspace(0.0, t_final, n_points)
    sol = solve_ivp(rhs, (0.0, t_final), np.concatenate([q0, qd0]), method=method, t_eval=t, rtol=rtol, atol=atol)
    if not sol.success or not np.isfinite(sol.y).all():
        raise ValueError(f"t_final: the integration failed before {t_final} s: {sol.message}")
    q, qd = sol.y[:n].T, sol.y[n:].T
    q_d, qd_d, _ = reference.arrays(t)
    tau = np.array([torque(tk, qk, qdk) for tk, qk, qdk in zip(t, q, qd)])
    return TrackingRun(t, q, qd, q_d, qd_d, q_d - q, qd_d - qd, tau)


# ---------------------------------------------------------------------------------------------------
# The independent check of (2)-(4): the nonlinear robot under the exact law
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ExactCheck:
    """The simulated e(t) (the nonlinear robot, exact law) against the closed form (4) at the times t."""

    t: np.ndarray
    e_simulated: np.ndarray
    e_closed_form: np.ndarray
    max_difference: float          # max over t and joints of |e_sim - e_(4)| [rad or m]
    max_rate_difference: float     # the same for ed
    run: TrackingRun


def exact_law_check(plant: ModelTerms, law: ModelTerms, reference: SinusoidReference, K_P, K_D, q0, qd0,
                    t_final: float, n_points: int = 201, rtol: float = 1e-9, atol: float = 1e-11) -> ExactCheck:
    """Simulate (5) with the law's model equal to the plant (e.g. the plant from Pinocchio, the law from the
    Lagrangian model or Pinocchio too) and compare e(t) with (4) from e(0) = q_d(0) - q0, ed(0) = qd_d(0) - qd0."""
    run = simulate(plant, law, reference, K_P, K_D, q0, qd0, t_final, n_points, rtol, atol)
    e_cf, ed_cf = error_history(run.t, run.e[0], run.ed[0], K_P, K_D)
    return ExactCheck(run.t, run.e, e_cf, float(np.abs(run.e - e_cf).max()), float(np.abs(run.ed - ed_cf).max()), run)


# ---------------------------------------------------------------------------------------------------
# Regulation with a model error: the steady error (6)
# ---------------------------------------------------------------------------------------------------
def steady_error_residual(plant: ModelTerms, law: ModelTerms, q_d, K_P, e) -> np.ndarray:
    """The left side of (6): M_hat(q) K_P e + c_hat(q, 0) + g_hat(q) - c(q, 0) - g(q), q = q_d - e (zero at the rest
    point; the c terms vanish at rest and are kept as a check of the models)."""
    q = q_d - e
    z = np.zeros_like(q)
    return (np.asarray(law.M(q)) @ (K_P * e) + np.asarray(law.c(q, z)) + np.asarray(law.g(q))
            - np.asarray(plant.c(q, z)) - np.asarray(plant.g(q)))


def steady_error(plant: ModelTerms, law: ModelTerms, q_d, K_P, tol: float = 1e-13) -> np.ndarray:
    """e_ss solving (6) with ``scipy.optimize.root`` (hybr), from e = K_P^{-1} M_hat(q_d)^{-1} (g(q_d) - g_hat(q_d));
    ValueError when the root finder fails or leaves a residual above 1e-9."""
    n = plant.n
    q_d = checks.finite_vector(q_d, n, "q_d")
    K_P = checks.positive_vector(K_P, n, "K_P")
    M_hat, _, g_hat = law.evaluate(q_d, np.zeros(n))
    _, _, g = plant.evaluate(q_d, np.zeros(n))
    guess = np.linalg.solve(M_hat, g - g_hat) / K_P
    sol = root(lambda e: steady_error_residual(plant, law, q_d, K_P, e), guess, method="hybr", tol=tol)
    residual = float(np.abs(steady_error_residual(plant, law, q_d, K_P, sol.x)).max()) if np.isfinite(sol.x).all() else np.inf
    if not sol.success or residual > 1e-9:
        raise ValueError(f"K_P: no rest point of (6) found near q_d ({sol.message}, residual {residual:.3g})")
    return sol.x


def settling_time(K_P, K_D, factor: float = 15.0) -> float:
    """factor / (the slowest decay rate of (2)): for each joint the decay rate is zeta w_n (zeta <= 1) or
    zeta w_n - w_n sqrt(zeta^2 - 1) (zeta > 1, the slow pole); e^{-15} ~ 3e-7 of the initial error remains."""
    w, z = frequency_and_damping(K_P, K_D)
    if (z <= 0).any():
        raise ValueError(f"K_D must be > 0 in every entry for the error to settle, got {np.asarray(K_D)}")
    rate = np.where(z <= 1.0, z * w, z * w - w * np.sqrt(np.maximum(z * z - 1.0, 0.0)))
    return checks.positive(factor, "factor") / float(rate.min())


@dataclass(frozen=True)
class SteadyErrorCheck:
    """Regulation with a model error: e_ss of (6), the simulated final e, their largest difference."""

    e_ss: np.ndarray
    e_simulated: np.ndarray
    max_difference: float
    run: TrackingRun


def steady_error_check(plant: ModelTerms, law: ModelTerms, q_d, K_P, K_D, q0=None, t_final: float | None = None,
                       n_points: int = 401, rtol: float = 1e-9, atol: float = 1e-11) -> SteadyErrorCheck:
    """Regulation to the constant q_d from rest at q0 (default q_d: the model error alone moves the robot),
    simulated over t_final (default ``settling_time``), and its final error compared with (6)."""
    n = plant.n
    q_d = checks.finite_vector(q_d, n, "q_d")
    e_ss = steady_error(plant, law, q_d, K_P)
    q0 = q_d.copy() if q0 is None else checks.finite_vector(q0, n, "q0")
    t_final = settling_time(checks.positive_vector(K_P, n, "K_P"), checks.positive_vector(K_D, n, "K_D")) \
        if t_final is None else t_final
    run = simulate(plant, law, SinusoidReference.constant(q_d), K_P, K_D, q0, np.zeros(n), t_final, n_points, rtol, atol)
    return SteadyErrorCheck(e_ss, run.final_error, float(np.abs(run.final_error - e_ss).max()), run)
