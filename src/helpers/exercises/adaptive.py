"""Family ex10: adaptive trajectory tracking (Slotine-Li) of a robot linear in its dynamic coefficients.

A draw is one of the library's kinds (``control.adaptive.KINDS``): a pendulum (with or without viscous
friction), a planar 2R in a horizontal or a vertical plane, or the PR robot; its physical parameters;
one instant (q, qd, q_d, qd_d, qdd_d and the current estimates a_hat) and the gains Lambda, K_D, Gamma
(diagonal); and a reference for a run, a set point or a sum of sinusoids. The convention is that of
``control.adaptive``: e = q_d - q, qd_r = qd_d + Lambda e, s = qd_r - qd; the law
tau = Y(q, qd, qd_r, qdd_r) a_hat + K_D s and the update law that makes V = 1/2 s^T M s +
1/2 a_tilde^T Gamma^{-1} a_tilde non-increasing (a_hat_dot = Gamma Y^T s).

Asked:

1. the regressor: for the pendulum kinds, a (defined in words: the inertia about the joint, the
   amplitude of the gravity torque, the friction coefficient) as expressions of the physical
   parameters and the entries of Y(q, qd, qd_r, qdd_r) as expressions; for the 2R and the PR (whose M
   and g are printed in terms of the stated a), the numbers of a and of Y at the instant;
2. at the instant: qd_r, s, tau and a_hat_dot;
3. Vdot along the closed loop as an expression in s and the gains, and its value at the instant;
4. the rank of the excitation matrix W = int_0^T Y_d^T Y_d dt along the run's reference (whether
   a_hat converges to a there).

Verified, independently of the library's symbolic model where it can be:

- the regressor identity Y a = M qdd_r + C qd_r + g + F_v qd_r symbolically (``regressor_residual``)
  and numerically at random points and at the instant against a model built here from the energies
  (centre-of-mass positions differentiated by complex steps, C from M's Christoffel symbols by central
  differences), with the printed M and g (or the pendulum's a answers) against the same model;
- Vdot + s^T (K_D + F_v) s = 0 symbolically (``V_dot_residual``), and at the instant numerically:
  dV/dt = s^T M sdot + 1/2 s^T Mdot s + a_tilde^T Gamma^{-1} a_hat_dot with the answers tau and
  a_hat_dot and the energies' model as the plant, against the answer -s^T (K_D + F_v) s;
- a ``solve_ivp`` run (``adaptive_sim.simulate``, ``check_run``): V non-increasing, V + D = V(0), the
  tracking error down to a fraction of its initial value; for a set point, the gravity torque at q_d
  learned (Y_d a_hat -> Y_d a) though a_hat need not converge;
- the rank of W by the library's Simpson rule against a trapezoid rule on a finer grid.

Rejected: an instant with s nearly zero (nothing to adapt; Vdot ~ 0), a set point where a gravity
column of Y_d nearly vanishes or a weakly exciting sum of sinusoids (the rank of W would hinge on
rounding), and a run too slow to show the tracking error fall.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.integrate import trapezoid

from helpers.control import adaptive as ad
from helpers.control import adaptive_sim as sim
from helpers.exercises.variant import Variant, worded
from helpers.statements import adaptive as words
from helpers.statements.adaptive import is_pendulum, joint_units, unit_text
from helpers.grading.answer import Check, expression_answer, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes

KEY = "ex10"
TITLE = "Adaptive control (Slotine-Li) of a robot linear in its dynamic coefficients"
G0 = 9.81
SAMPLES = 61                  # samples of the run
RUN_RTOL, RUN_ATOL = 1e-6, 1e-8
T_FINAL = {"pendulum": 4.0, "pendulum_friction": 4.0, "2R_horizontal": 3.0, "2R_vertical": 3.0, "PR": 3.0}
MIN_S = 0.05                  # |s| at the instant below this: nothing to adapt
MIN_COLUMN = 0.15             # |sin q_d|, |cos q_d ...| of a set point's gravity columns
MIN_EXCITATION = 1e-5         # lambda_min / lambda_max of W for a sum of sinusoids
TRACK_RATIO = 0.5             # max |e| over the last 10 % of the run / |e(0)|
LEARNED_RATIO = 0.2           # set point: |Y_d (a_hat(T) - a)| / |Y_d (a_hat(0) - a)|
MODEL_BOUND = 1e-7            # Y a vs the energies' model, relative
VDOT_BOUND = 1e-6             # the numeric Vdot at the instant, relative
V_INCREASE_BOUND = 1e-6
V_BALANCE_BOUND = 1e-5
FD_STEP = 1e-5


def _r(x, digits=2) -> float:
    return float(round(float(x), digits))


def _sig(x, digits=3) -> float:
    x = float(x)
    if x == 0:
        return 0.0
    return float(round(x, digits - 1 - int(math.floor(math.log10(abs(x))))))


RATE_UNITS = {"kg m^2": "kg m^2/s", "N m": "N m/s", "N m s": "N m", "kg": "kg/s", "kg m": "kg m/s", "N": "N/s"}


def coefficient_units(kind: str) -> tuple[str, ...]:
    if is_pendulum(kind):
        return ("kg m^2", "N m", "N m s")[:ad.model(kind).p]
    if kind.startswith("2R"):
        return ("kg m^2",) * 3 + (("N m",) * 2 if kind == "2R_vertical" else ())
    return ("kg", "kg m", "kg m^2", "N", "N m")


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad; the PR's q1 in m)."""

    kind: str
    values: tuple[tuple[str, float], ...]     # physical parameters, in ``adaptive.PARAMETERS`` order
    q: tuple[float, ...]                      # the instant
    qd: tuple[float, ...]
    q_d: tuple[float, ...]
    qd_d: tuple[float, ...]
    qdd_d: tuple[float, ...]
    a_hat: tuple[float, ...]
    Lambda: tuple[float, ...]                 # diagonal gains
    K_D: tuple[float, ...]
    Gamma: tuple[float, ...]
    offset: tuple[float, ...]                 # the run's reference q_d(t) = offset + amplitudes @ sin(omegas t)
    amplitudes: tuple[tuple[float, ...], ...]
    omegas: tuple[float, ...]
    e0: tuple[float, ...]                     # the run starts at q0 = q_d(0) - e0, at rest, from a_hat
    t_final: float

    @property
    def n(self) -> int:
        return len(self.q)

    @property
    def p(self) -> int:
        return len(self.a_hat)

    @property
    def value_dict(self) -> dict:
        return dict(self.values)

    @property
    def set_point(self) -> bool:
        return not self.omegas

    @property
    def reference(self) -> sim.Reference:
        if self.set_point:
            return sim.set_point(self.offset)
        return sim.sinusoids(self.offset, self.amplitudes, self.omegas)

    @property
    def q0(self) -> np.ndarray:
        return np.array(self.offset) - np.array(self.e0)

    def gains(self):
        return np.diag(self.Lambda), np.diag(self.K_D), np.diag(self.Gamma)


def _physical(kind: str, rng: np.random.Generator) -> dict:
    if is_pendulum(kind):
        m, d = _r(rng.uniform(0.5, 3.0), 1), _r(rng.uniform(0.15, 0.5))
        v = {"m": m, "d": d, "I": _r(m * rng.uniform(0.5, 1.5) * (2 * d) ** 2 / 12, 4), "g0": G0}
        if kind == "pendulum_friction":
            v["F_v"] = _r(rng.uniform(0.05, 0.8))
        return v
    if kind.startswith("2R"):
        l1, l2 = _r(rng.uniform(0.5, 1.0)), rng.uniform(0.4, 0.9)
        m1, m2 = _r(rng.uniform(2.0, 8.0), 1), _r(rng.uniform(1.0, 5.0), 1)
        v = {"m1": m1, "m2": m2, "d1": _r(rng.uniform(0.35, 0.65) * l1), "d2": _r(rng.uniform(0.35, 0.65) * l2),
             "I_1z": _r(m1 * l1 * l1 / 12, 3), "I_2z": _r(m2 * l2 * l2 / 12, 3), "l1": l1}
        if kind == "2R_vertical":
            v["g0"] = G0
        return v
    m2, L = _r(rng.uniform(1.0, 5.0), 1), rng.uniform(0.4, 1.0)
    return {"m1": _r(rng.uniform(2.0, 8.0), 1), "m2": m2, "d_c2": _r(rng.uniform(0.35, 0.65) * L),
            "I_c2": _r(m2 * L * L / 12, 3), "g0": G0}


def draw(rng: np.random.Generator) -> Params:
    kind = str(rng.choice(ad.KINDS))
    mo = ad.model(kind)
    n = mo.n
    values = _physical(kind, rng)
    a = mo.a_num(values)
    prismatic = np.array([kind == "PR" and i == 0 for i in range(n)])
    scale = np.where(prismatic, 0.3, 1.0)  # m for the PR's slider, rad otherwise
    q = tuple(_r(x) for x in scale * rng.uniform(-1.2, 1.2, n))
    qd = tuple(_r(x) for x in scale * rng.uniform(-1.0, 1.0, n))
    q_d = tuple(_r(x + y) for x, y in zip(q, scale * rng.uniform(-0.3, 0.3, n)))
    qd_d = tuple(_r(x) for x in scale * rng.uniform(-1.0, 1.0, n))
    qdd_d = tuple(_r(x) for x in scale * rng.uniform(-2.0, 2.0, n))
    a_hat = tuple(_sig(x * rng.uniform(0.5, 1.5)) for x in a)
    M_typ = np.diag(mo.terms(values)[0](np.zeros(n)))
    Lambda = tuple(float(x) for x in rng.integers(2, 7, n))
    K_D = tuple(_sig(x * rng.uniform(15.0, 40.0), 2) for x in M_typ)
    Gamma = tuple(_sig(rng.uniform(2.0, 10.0) * (abs(x) + 1.0), 2) for x in a)
    offset = tuple(_r(x) for x in scale * rng.uniform(-0.8, 0.8, n))
    if rng.random() < 0.4:
        amplitudes, omegas = tuple(() for _ in range(n)), ()
    else:
        K = int(rng.integers(2, 4))
        omegas = tuple(sorted(_r(x, 1) for x in rng.choice(np.arange(0.5, 3.01, 0.1), K, replace=False)))
        amplitudes = tuple(tuple(_r(s * rng.uniform(0.15, 0.5)) for _ in range(K)) for s in scale)
    e0 = tuple(_r(s * rng.choice([-1, 1]) * rng.uniform(0.1, 0.3)) for s in scale)
    return Params(kind, tuple((k, float(values[k])) for k in ad.PARAMETERS[kind]), q, qd, q_d, qd_d, qdd_d, a_hat,
                  Lambda, K_D, Gamma, offset, amplitudes, omegas, e0, T_FINAL[kind])


def desired_regressor(params: Params, q_d) -> np.ndarray:
    """Y_d at a set point: Y(q_d, 0, 0, 0), the gravity columns alone."""
    z = np.zeros(params.n)
    return ad.model(params.kind).Y_num(q_d, z, z, z)


def reject(params: Params) -> str | None:
    Lam, K, Gam = params.gains()
    step = ad.solve(params.kind, params.q, params.qd, params.q_d, params.qd_d, params.qdd_d, params.a_hat, Lam, K, Gam)
    if np.abs(step.s).max() < MIN_S:
        return f"s at the instant is nearly zero (max |s_i| = {np.abs(step.s).max():.3f} < {MIN_S}): nothing to adapt"
    if params.set_point:
        Yd = desired_regressor(params, params.offset)
        columns = [float(np.abs(Yd[:, j]).max()) for j in range(params.p) if np.abs(Yd[:, j]).max() > 0]
        if columns and min(columns) < MIN_COLUMN:
            return (f"the set point makes a gravity column of Y_d nearly vanish (|entry| = {min(columns):.3f} < "
                    f"{MIN_COLUMN}): the rank of W would hinge on rounding")
    else:
        ex = sim.excitation(params.kind, params.reference, params.t_final)
        ratio = ex.eigenvalues[0] / ex.eigenvalues[-1]
        if ratio < MIN_EXCITATION:
            return (f"the sinusoids excite weakly (lambda_min/lambda_max of W = {ratio:.1e} < {MIN_EXCITATION:g}): "
                    "the rank of W would hinge on rounding")
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    step: ad.AdaptiveStep
    a: np.ndarray                    # the true coefficients (numbers)
    a_expr: tuple                    # a in the physical parameters (sympy)
    Y_expr: sp.Matrix                # Y(q, qd, qd_r, qdd_r) (sympy)
    V_dot_expr: sp.Expr              # -s^T (K_D + F_v) s in the symbols s_i, K_Di (F_v)
    V_dot: float                     # at the instant
    excitation: sim.Excitation
    mistakes: dict                   # name -> the AdaptiveStep of the library's wrong formula


@lru_cache(maxsize=None)
def lyapunov_symbols(kind: str):
    """(s, K_D, the Vdot expression -s^T (K_D + F_v) s) in the symbols s_i, K_Di (and F_v)."""
    mo = ad.model(kind)
    s = sp.Matrix(sp.symbols(f"s1:{mo.n + 1}", real=True))
    K = sp.diag(*sp.symbols(f"K_D1:{mo.n + 1}", positive=True))
    return s, K, sp.expand(-(s.T * (K + mo.F) * s)[0])


def solve(params: Params) -> Solution:
    kind = params.kind
    mo = ad.model(kind)
    Lam, K, Gam = params.gains()
    args = (kind, params.q, params.qd, params.q_d, params.qd_d, params.qdd_d, params.a_hat, Lam, K, Gam)
    step = ad.solve(*args)
    F = mo.terms(params.value_dict)[3]
    V_dot = -float(step.s @ (K + F) @ step.s)
    mistakes = {name: f(*args) for name, f in ad.mistakes_for(kind).items()}
    ex = sim.excitation(kind, params.reference, params.t_final)
    return Solution(step, mo.a_num(params.value_dict), tuple(mo.a), mo.Y, lyapunov_symbols(kind)[2], V_dot, ex, mistakes)


# ---------------------------------------------------------------------------------------------------
# Verification: a model from the energies, typed here
# ---------------------------------------------------------------------------------------------------
def _bodies(kind: str, v: dict, q):
    """[(mass, inertia, CoM position in the plane (complex-step safe), angular-rate row)], gravity vector."""
    if is_pendulum(kind):
        return [(v["m"], v["I"], np.array([v["d"] * np.sin(q[0]), -v["d"] * np.cos(q[0])]), np.array([1.0]))], \
            np.array([0.0, -v["g0"]])
    if kind.startswith("2R"):
        c1, s1, c12, s12 = np.cos(q[0]), np.sin(q[0]), np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
        p1 = v["d1"] * np.array([c1, s1])
        p2 = v["l1"] * np.array([c1, s1]) + v["d2"] * np.array([c12, s12])
        return [(v["m1"], v["I_1z"], p1, np.array([1.0, 0.0])), (v["m2"], v["I_2z"], p2, np.array([1.0, 1.0]))], \
            np.array([0.0, -v.get("g0", 0.0)])
    # PR, in the (x0, z0) plane with z0 down along gravity
    p1 = np.array([0.0 * q[0], q[0]])
    p2 = np.array([v["d_c2"] * np.cos(q[1]), q[0] - v["d_c2"] * np.sin(q[1])])
    return [(v["m1"], 0.0, p1, np.array([0.0, 0.0])), (v["m2"], v["I_c2"], p2, np.array([0.0, 1.0]))], \
        np.array([0.0, v["g0"]])


def _complex_jacobian(f, q, h=1e-30) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.column_stack([np.imag(f(q + 1j * h * e)) / h for e in np.eye(q.size)])


def energy_M(kind: str, v: dict, q) -> np.ndarray:
    """M(q) = sum m J_c^T J_c + I j^T j, J_c by complex steps of the CoM positions."""
    n = len(q)
    M = np.zeros((n, n))
    bodies, _ = _bodies(kind, v, np.asarray(q, dtype=float))
    for k, (m, I, _p, w) in enumerate(bodies):
        J = _complex_jacobian(lambda x: _bodies(kind, v, x)[0][k][2], q)
        M += m * J.T @ J + I * np.outer(w, w)
    return M


def energy_g(kind: str, v: dict, q) -> np.ndarray:
    """g(q) = dU/dq with U = -sum m g_vec^T p_c, by complex steps."""
    def U(x):
        bodies, grav = _bodies(kind, v, x)
        return np.array([-sum(m * grav @ p for m, _I, p, _w in bodies)])
    return _complex_jacobian(U, q)[0]


def energy_dM(kind: str, v: dict, q, h=FD_STEP) -> np.ndarray:
    """dM/dq_k (n x n x n, last index k) by central differences."""
    q = np.asarray(q, dtype=float)
    return np.stack([(energy_M(kind, v, q + h * e) - energy_M(kind, v, q - h * e)) / (2 * h) for e in np.eye(q.size)],
                    axis=-1)


def energy_C(kind: str, v: dict, q, qd) -> np.ndarray:
    """C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k (Christoffel symbols of M)."""
    D = energy_dM(kind, v, q)
    c = 0.5 * (D + np.transpose(D, (0, 2, 1)) - np.transpose(D, (2, 1, 0)))
    return c @ np.asarray(qd, dtype=float)


def energy_F(kind: str, v: dict) -> np.ndarray:
    n = 1 if is_pendulum(kind) else 2
    return v.get("F_v", 0.0) * np.eye(n)


def printed_model(kind: str, a, q) -> tuple[np.ndarray, np.ndarray]:
    """M(q) and g(q) of the statement's formulas with the coefficients a (2R and PR)."""
    if kind.startswith("2R"):
        a1, a2, a3 = a[:3]
        c2 = math.cos(q[1])
        M = np.array([[a1 + 2 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]])
        g = (np.array([a[3] * math.cos(q[0]) + a[4] * math.cos(q[0] + q[1]), a[4] * math.cos(q[0] + q[1])])
             if kind == "2R_vertical" else np.zeros(2))
        return M, g
    a1, a2, a3, a4, a5 = a
    c2 = math.cos(q[1])
    return np.array([[a1, -a2 * c2], [-a2 * c2, a3]]), np.array([-a4, a5 * c2])


def verify(params: Params, sol: Solution) -> list[Check]:
    kind, v = params.kind, params.value_dict
    mo = ad.model(kind)
    n, p = mo.n, mo.p
    checks = []
    residual = ad.regressor_residual(kind)
    checks.append(Check("regressor identity (symbolic)", residual == sp.zeros(n, 1),
                        "Y a − (M q̈_r + C q̇_r + g + F_v q̇_r) expanded with sin² = 1 − cos²: "
                        f"{list(residual)}", 0.0 if residual == sp.zeros(n, 1) else 1.0, 0.0))

    # Y a against the energies' model at random points and at the instant
    rng = np.random.default_rng(10)
    scale = np.where([kind == "PR" and i == 0 for i in range(n)], 0.5, math.pi)
    points = [(scale * rng.uniform(-1, 1, n), *rng.uniform(-2, 2, (3, n))) for _ in range(5)]
    points.append((np.array(params.q), np.array(params.qd), sol.step.qd_r, sol.step.qdd_r))
    F = energy_F(kind, v)
    worst = 0.0
    for q, qd, w, acc in points:
        q, qd = np.asarray(q), np.asarray(qd)
        E = energy_M(kind, v, q) @ acc + energy_C(kind, v, q, qd) @ w + energy_g(kind, v, q) + F @ w
        Ya = mo.Y_num(q, qd, w, acc) @ sol.a
        worst = max(worst, float(np.abs(Ya - E).max() / max(1.0, np.abs(E).max())))
    checks.append(Check("Y a vs the energies' model", bool(worst <= MODEL_BOUND),
                        "M q̈_r + C q̇_r + g + F_v q̇_r with M from the centre-of-mass positions (complex steps), C from "
                        f"its Christoffel symbols (central differences), at 5 random points and the instant: max relative "
                        f"difference {worst:.1e} (bound {MODEL_BOUND:g})", worst, MODEL_BOUND))

    # the printed model (2R, PR) or the pendulum's a answers against the same model
    worst = 0.0
    if is_pendulum(kind):
        # a1 is the inertia about the joint, a2 the largest gravity torque: M and g(pi/2) of the energies
        a_model = [energy_M(kind, v, [0.3])[0, 0], energy_g(kind, v, [math.pi / 2])[0], v.get("F_v")][:p]
        worst = float(np.abs(sol.a - a_model).max() / np.abs(a_model).max())
        what = "a1 = M, a2 = g(π/2) (and a3 = F_v) of the energies' model"
    else:
        for q in rng.uniform(-math.pi, math.pi, (5, 2)):
            Mp, gp = printed_model(kind, sol.a, q)
            Me, ge = energy_M(kind, v, q), energy_g(kind, v, q)
            worst = max(worst, float(max(np.abs(Mp - Me).max(), np.abs(gp - ge).max()) / max(1.0, np.abs(ge).max())))
        what = "the printed M(q), g(q) with the numbers of a, against the energies' model at 5 random q"
    checks.append(Check("coefficients a vs the energies' model", bool(worst <= MODEL_BOUND),
                        f"{what}: max relative difference {worst:.1e} (bound {MODEL_BOUND:g})", worst, MODEL_BOUND))

    residual = ad.V_dot_residual(kind)
    checks.append(Check("Lyapunov proof (symbolic)", residual == 0,
                        f"V̇ + sᵀ(K_D + F_v)s along the closed loop by the chain rule, simplified: {residual}",
                        0.0 if residual == 0 else 1.0, 0.0))
    checks.append(_instant_V_dot(params, sol))
    checks.extend(_run_checks(params, sol))
    checks.append(_rank_check(params, sol))
    return checks


def _instant_V_dot(params: Params, sol: Solution) -> Check:
    """dV/dt at the instant with the answers tau, a_hat_dot and the energies' model as the plant."""
    kind, v = params.kind, params.value_dict
    Lam, K, Gam = params.gains()
    q, qd = np.array(params.q), np.array(params.qd)
    q_d, qd_d, qdd_d = np.array(params.q_d), np.array(params.qd_d), np.array(params.qdd_d)
    s = qd_d + Lam @ (q_d - q) - qd
    M, C, g, F = energy_M(kind, v, q), energy_C(kind, v, q, qd), energy_g(kind, v, q), energy_F(kind, v)
    qdd = np.linalg.solve(M, sol.step.tau - C @ qd - g - F @ qd)
    s_dot = qdd_d + Lam @ (qd_d - qd) - qdd
    M_dot = energy_dM(kind, v, q) @ qd
    a_tilde = np.array(params.a_hat) - sol.a
    V_dot = float(s @ M @ s_dot + 0.5 * s @ M_dot @ s + a_tilde @ np.linalg.solve(Gam, sol.step.a_hat_dot))
    err = abs(V_dot - sol.V_dot) / max(1.0, abs(sol.V_dot))
    err = max(err, float(np.abs(s - sol.step.s).max()))
    return Check("V̇ at the instant by the closed loop", bool(err <= VDOT_BOUND),
                 f"sᵀ M ṡ + ½ sᵀ Ṁ s + ãᵀ Γ⁻¹ â̇ with the answers τ, â̇ and the energies' model as the plant: "
                 f"{V_dot:.6f} W against −sᵀ(K_D + F_v)s = {sol.V_dot:.6f} W; relative difference {err:.1e} "
                 f"(bound {VDOT_BOUND:g})", err, VDOT_BOUND)


def simulate(params: Params, samples: int = SAMPLES) -> sim.AdaptiveRun:
    """The run of the statement: from q0 = q_d(0) - e0 at rest with the instant's a_hat and gains."""
    Lam, K, Gam = params.gains()
    return sim.simulate(params.kind, params.value_dict, params.reference, params.q0, np.zeros(params.n),
                        params.a_hat, Lam, K, Gam, params.t_final, samples=samples, rtol=RUN_RTOL, atol=RUN_ATOL)


def _run_checks(params: Params, sol: Solution) -> list[Check]:
    run = simulate(params)
    c = sim.check_run(run)
    where = f"solve_ivp (LSODA) over {params.t_final:g} s, {run.t.size} samples"
    checks = [
        Check("simulated V non-increasing", bool(c.V_increase <= V_INCREASE_BOUND and c.V_balance <= V_BALANCE_BOUND),
              f"{where}: largest increase of V between samples {c.V_increase:.1e} V(0) (bound {V_INCREASE_BOUND:g}), "
              f"|V + ∫sᵀ(K_D + F_v)s dt − V(0)| ≤ {c.V_balance:.1e} V(0) (bound {V_BALANCE_BOUND:g}); "
              f"V from {run.V[0]:.4g} to {run.V[-1]:.4g} J", max(c.V_increase, c.V_balance), V_BALANCE_BOUND),
    ]
    ratio = c.e_final / c.e_initial
    checks.append(Check("simulated tracking error falls", bool(ratio <= TRACK_RATIO),
                        f"{where}: max |e| over the last 10 % of the run {c.e_final:.2e} against |e(0)| = "
                        f"{c.e_initial:.3g} (ratio {ratio:.3f}, bound {TRACK_RATIO}); ‖â − a‖ from "
                        f"{c.a_error_initial:.4g} to {c.a_error_final:.4g}", ratio, TRACK_RATIO))
    if params.set_point:
        Yd = desired_regressor(params, params.offset)
        before = float(np.abs(Yd @ (run.a_hat[0] - run.a)).max())
        after = float(np.abs(Yd @ (run.a_hat[-1] - run.a)).max())
        ratio = after / before if before > 0 else 0.0
        checks.append(Check("set point: the gravity torque at q_d is learned", bool(ratio <= LEARNED_RATIO or after < 1e-3),
                            f"|Y_d (â − a)| at q_d from {before:.4g} to {after:.4g} N m (ratio {ratio:.3f}, bound "
                            f"{LEARNED_RATIO}), while ‖â − a‖ goes from {c.a_error_initial:.4g} to {c.a_error_final:.4g}",
                            ratio, LEARNED_RATIO))
    return checks


def _rank_check(params: Params, sol: Solution) -> Check:
    mo = ad.model(params.kind)
    t = np.linspace(0.0, params.t_final, 1201)
    Ys = []
    for tk in t:
        q_d, qd_d, qdd_d = params.reference.at(tk)
        Ys.append(mo.Y_num(q_d, qd_d, qd_d, qdd_d))
    Ys = np.array(Ys)
    W = trapezoid(np.einsum("tij,tik->tjk", Ys, Ys), t, axis=0)
    eig = np.linalg.eigvalsh(0.5 * (W + W.T))
    rank = int(np.sum(eig > 1e-9 * max(eig[-1], 1e-300)))
    ok = rank == sol.excitation.rank
    return Check("rank of W by a second quadrature", ok,
                 f"trapezoid rule on {t.size} points: rank {rank}, library's Simpson rule: rank {sol.excitation.rank} "
                 f"(of p = {params.p}); eigenvalues {', '.join(f'{x:.3g}' for x in eig)}", float(not ok), 0.0)


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.adaptive)
# ---------------------------------------------------------------------------------------------------
MISTAKE_TEXT = {
    "Y_without_qd_r": "this uses the regressor of computed torque, Y(q, q̇, q̇, q̈_d): Slotine–Li evaluates Y on the "
                      "reference motion, Y(q, q̇, q̇_r, q̈_r) with q̇_r = q̇_d + Λe, q̈_r = q̈_d + Λė",
    "update_sign": "the update law's sign is flipped: with ã = â − a the cross term −sᵀYã cancels only for "
                   "â̇ = +Γ Yᵀ s",
    "no_damping": "the term K_D s is missing: τ = Y â + K_D s",
    "error_sign": "the sign of e is flipped: e = q_d − q, so q̇_r = q̇_d + Λ(q_d − q) and s = q̇_r − q̇",
    "C_times_qd": "C q̇ is used for C q̇_r: the regressor is that of M q̈_r + C(q, q̇) q̇_r + g",
}


def _mistakes(sol: Solution, field: str, names) -> list[tuple]:
    return [(k, MISTAKE_TEXT[k], getattr(sol.mistakes[k], field)) for k in names if k in sol.mistakes]


def _shared_rng(seed: int, tag: int) -> np.random.Generator:
    return np.random.default_rng([seed, tag])


def _answers(seed: int, params: Params, sol: Solution):
    kind = params.kind
    mo = ad.model(kind)
    ju, cu = joint_units(kind), coefficient_units(kind)
    vel = unit_text(u + "/s" for u in ju)
    force = unit_text("N" if u == "m" else "N m" for u in ju)
    rate = unit_text(RATE_UNITS[u] for u in cu)
    answers = []
    if is_pendulum(kind):
        labels = {0: "a_1", 1: "a_2", 2: "a_3"}
        for l, expr in enumerate(sol.a_expr):
            answers.append(expression_answer(f"a{l + 1}", labels[l], expr, _shared_rng(seed, 1), unit=cu[l],
                                             variables=mo.params))
        variables = (*mo.q, *mo.qd, *mo.qd_r, *mo.qdd_r)
        subs = {**dict(zip(mo.qd_r, mo.qd)), **dict(zip(mo.qdd_r, sp.symbols(f"qdd_d1:{mo.n + 1}", real=True)))}
        for l in range(mo.p):
            answer = expression_answer(f"Y1{l + 1}", f"Y_{{1{l + 1}}}", sol.Y_expr[0, l], _shared_rng(seed, 2),
                                       variables=variables)
            wrong = sol.Y_expr[0, l].xreplace(subs)
            if wrong.free_symbols <= set(variables):
                answer = with_mistakes(answer, ("Y_without_qd_r", MISTAKE_TEXT["Y_without_qd_r"], wrong))
            answers.append(answer)
    else:
        answers.append(vector_answer("a", r"\boldsymbol a", sol.a, unit_text(cu), note="a_1 … a_p in the order stated"))
        answers.append(with_mistakes(
            vector_answer("Y", r"\boldsymbol Y(\boldsymbol q, \dot{\boldsymbol q}, \dot{\boldsymbol q}_r, \ddot{\boldsymbol q}_r)",
                          sol.step.Y, "", matrix=True, note="row by row, SI units"),
            *_mistakes(sol, "Y", ("Y_without_qd_r", "error_sign", "C_times_qd"))))
    answers += [
        with_mistakes(vector_answer("qd_r", r"\dot{\boldsymbol q}_r", sol.step.qd_r, vel), *_mistakes(sol, "qd_r", ("error_sign",))),
        with_mistakes(vector_answer("s", r"\boldsymbol s", sol.step.s, vel), *_mistakes(sol, "s", ("error_sign",))),
        with_mistakes(vector_answer("tau", r"\boldsymbol\tau", sol.step.tau, force),
                      *_mistakes(sol, "tau", ("Y_without_qd_r", "no_damping", "error_sign", "C_times_qd"))),
        with_mistakes(vector_answer("a_hat_dot", r"\dot{\hat{\boldsymbol a}}", sol.step.a_hat_dot, rate),
                      *_mistakes(sol, "a_hat_dot", ("update_sign", "Y_without_qd_r", "error_sign", "C_times_qd"))),
    ]
    s_sym, K_sym, _ = lyapunov_symbols(kind)
    variables = (*s_sym, *K_sym.diagonal(), *([mo.params[-1]] if kind == "pendulum_friction" else []))
    answers.append(expression_answer("V_dot_expr", r"\dot V(\boldsymbol s)", sol.V_dot_expr, _shared_rng(seed, 3),
                                     unit="W", variables=variables, note="in the entries of s and of K_D"))
    answers.append(number_answer("V_dot", r"\dot V \text{ at the instant}", sol.V_dot, "W"))
    answers.append(number_answer("rank_W", r"\operatorname{rank}\boldsymbol W", sol.excitation.rank, rtol=0.0, atol=0.01,
                                 note=f"an integer from 0 to p = {params.p}"))
    return tuple(answers)


def data(params: Params, sol: Solution) -> dict:
    mo = ad.model(params.kind)
    return {
        "kind": params.kind, "n": len(joint_units(params.kind)), "joints": list(joint_units(params.kind)),
        "parameters": dict(params.values),
        "coefficients": [str(x).replace("**", "^") for x in mo.a],
        "convention": "e = q_d - q, qd_r = qd_d + Lambda e, qdd_r = qdd_d + Lambda ed, s = qd_r - qd",
        "law": "tau = Y(q, qd, qd_r, qdd_r) a_hat + K_D s; a_hat_dot makes V = 1/2 s^T M s + 1/2 a_tilde^T Gamma^-1 a_tilde "
               "non-increasing, a_tilde = a_hat - a",
        "gains": {"Lambda": list(params.Lambda), "K_D": list(params.K_D), "Gamma": list(params.Gamma)},
        "instant": {"q": list(params.q), "qd": list(params.qd), "q_d": list(params.q_d), "qd_d": list(params.qd_d),
                    "qdd_d": list(params.qdd_d), "a_hat": list(params.a_hat)},
        "run": {"reference": "set point" if params.set_point else "sinusoids",
                "offset": list(params.offset), "amplitudes": [list(r) for r in params.amplitudes],
                "omegas": list(params.omegas), "q0": [round(float(x), 12) for x in params.q0],
                "qd0": [0.0] * params.n, "a_hat0": list(params.a_hat), "T": params.t_final},
        "figure_alt": words.figure_alt(params),
    }


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(seed, params, solution))
