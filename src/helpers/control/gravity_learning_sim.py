"""Independent checks of ``gravity_learning``: the arm as a Pinocchio model, its settling runs with
``solve_ivp``, and the iterative learning run as an experiment.

The arm of ``gravity_learning.Arm`` is built as a DH robot (rows (0, l_i, 0, q_i), link i's CoM at
(d_i - l_i, 0, 0) in frame i, inertia diag(0, 0, I_i)) by ``robots.pinocchio_model.PinocchioBuilder``,
with Pinocchio's gravity set to (0, -g0, 0). Pinocchio then gives, sharing no code with the closed
forms (1)-(3) of ``gravity_learning``:

    g(q)       = pin.computeGeneralizedGravity,      dg/dq = pin.computeGeneralizedGravityDerivatives,
    M(q)       = pin.crba,                           qdd   = pin.aba(q, qdot, tau)  (forward dynamics).

**A settling run** starts at rest at q_start and applies a PD with a constant input,

    tau = K (q_d - q) - K_D qdot + u,                                                            (S1)

integrating xdot = (qdot, aba(q, qdot, tau)) with LSODA (Adams steps here, the fewest right-hand-side
calls for these smooth decaying motions) until the robot is at rest: max(||qdot|| / V_REST, ||qdd|| /
A_REST) <= 1, tested every WINDOW s of scipy's ``odeint`` (fast) or as a terminal event of ``solve_ivp``
(``method="solve_ivp"``, located within a step; the same integrator, slower). Near a rest point
||q - q_rest|| ~ ||(K + dg/dq)^{-1} M qdd||, so the tolerances give positions to ~1e-9 rad for the
gains of the exercises; K_D near critical damping (``critical_damping``) keeps the runs short.

**The learning experiment** (``simulate_learning``) repeats the course's loop on the simulated robot:
iteration i runs (S1) with K = gamma K_P and u = u_{i-1} from the rest of iteration i - 1, reads the
rest q_i off the simulation and updates u_i = gamma K_P (q_d - q_i) + u_{i-1}, the implementable form
of (16), which needs no model. Its q_i and u_i are compared with the root finder's.

**The equilibria** of (7) are checked by their residual with Pinocchio's g, the stability test (13)
with Pinocchio's dg/dq, and by settling runs of (6) from starts q_e +- delta v (v the eigenvector of the
smallest eigenvalue of K_P + dg/dq): a stable equilibrium must be returned to, an unstable one left,
and every run must end at one of the equilibria found.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin
import sympy as sp
from scipy.integrate import odeint, solve_ivp

from helpers.control.gravity_learning import (Arm, Iterates, RestPoint, gain_matrix, gravity, gravity_bound,
                                              gravity_jacobian)
from helpers.robots import checks
from helpers.robots.dh import dh_table, joint_symbols
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.pinocchio_model import PinocchioBuilder

#: The rest event: ||qdot|| <= V_REST [rad/s] and ||qdd|| <= A_REST [rad/s^2].
V_REST, A_REST = 1e-8, 1e-7
#: Default horizon of a settling run [s] (the event ends it earlier) and the integrator's tolerances.
T_MAX, RTOL, ATOL = 40.0, 1e-8, 1e-10
#: The rest test's period for ``settle(method="odeint")`` [s].
WINDOW = 0.25
#: Offset of the starts near an equilibrium [rad].
DELTA = 0.05


@lru_cache(maxsize=None)
def _builder(n: int) -> PinocchioBuilder:
    """The DH table and links of a planar nR arm, symbolic in l_i, d_i, m_i, I_i (lambdified once)."""
    l, d, m, I = (sp.symbols(f"{name}1:{n + 1}", positive=True) for name in ("l", "d", "m", "I"))
    table = dh_table([(0, l[i], 0, None) for i in range(n)], "R" * n, joint_symbols(n))
    links = [LinkInertia(m[i], sp.Matrix([d[i] - l[i], 0, 0]), sp.diag(0, 0, I[i])) for i in range(n)]
    return PinocchioBuilder(table, links, (*l, *d, *m, *I))


def pinocchio_arm(arm: Arm) -> tuple[pin.Model, pin.Data]:
    """The arm as a Pinocchio model (gravity (0, -g0, 0)) and its data."""
    model = _builder(arm.n).model([*arm.l, *arm.d, *arm.m, *arm.I])
    model.gravity = pin.Motion(np.array([0.0, -arm.g0, 0.0]), np.zeros(3))
    return model, model.createData()


def pinocchio_gravity(model: pin.Model, data: pin.Data, q) -> np.ndarray:
    """g(q) by ``pin.computeGeneralizedGravity``."""
    return np.array(pin.computeGeneralizedGravity(model, data, np.asarray(q, dtype=float)), copy=True)


def pinocchio_gravity_jacobian(model: pin.Model, data: pin.Data, q) -> np.ndarray:
    """dg/dq(q) by ``pin.computeGeneralizedGravityDerivatives``."""
    return np.array(pin.computeGeneralizedGravityDerivatives(model, data, np.asarray(q, dtype=float)), copy=True)


def gravity_errors(arm: Arm, n_samples: int = 200, seed: int = 0) -> dict:
    """The closed forms (2), (3), (4) against Pinocchio on random configurations of [-pi, pi]^n.

    Returns max |g - g_pin|, max |dg/dq - dg/dq_pin|, the largest sampled ||dg/dq_pin||_2 (must not
    exceed alpha) and |alpha - ||dg/dq_pin(pi/2, 0, ..)||_2| (alpha is attained there)."""
    n_samples = checks.count(n_samples, "n_samples")
    model, data = pinocchio_arm(arm)
    rng = np.random.default_rng(seed)
    g_err = dg_err = sampled = 0.0
    for q in rng.uniform(-np.pi, np.pi, (n_samples, arm.n)):
        g_err = max(g_err, float(np.abs(gravity(arm, q) - pinocchio_gravity(model, data, q)).max()))
        J = pinocchio_gravity_jacobian(model, data, q)
        dg_err = max(dg_err, float(np.abs(gravity_jacobian(arm, q) - J).max()))
        sampled = max(sampled, float(np.linalg.norm(J, 2)))
    q_up = np.zeros(arm.n)
    q_up[0] = np.pi / 2
    alpha = gravity_bound(arm)
    return {"g": g_err, "dg_dq": dg_err, "sampled_alpha": sampled, "alpha": alpha,
            "alpha_at_upright": abs(alpha - float(np.linalg.norm(pinocchio_gravity_jacobian(model, data, q_up), 2)))}


def critical_damping(arm: Arm, K, q) -> np.ndarray:
    """diag(2 sqrt(K_jj M_jj(q))) with Pinocchio's M: a K_D near critical damping at q, for short runs."""
    model, data = pinocchio_arm(arm)
    K = gain_matrix(K, arm.n, "K")
    M = pin.crba(model, data, checks.finite_vector(q, arm.n, "q"))
    return np.diag(2.0 * np.sqrt(np.diag(K) * np.diag(M)))


def settling_rate(arm: Arm, K, K_D, q) -> float:
    """min -Re(lambda) of the closed loop (S1) linearized at a rest point q: x' = [[0, I], [-M^{-1} H, -M^{-1} K_D]] x,
    H = K + dg/dq(q) (Pinocchio's M, dg/dq); a rest run lasts about ln(1/tolerance) over this rate."""
    model, data = pinocchio_arm(arm)
    n = arm.n
    K, K_D = gain_matrix(K, n, "K"), gain_matrix(K_D, n, "K_D")
    q = checks.finite_vector(q, n, "q")
    M = np.array(pin.crba(model, data, q), copy=True)
    H = K + pinocchio_gravity_jacobian(model, data, q)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, H), -np.linalg.solve(M, K_D)]])
    return float(-np.linalg.eigvals(A).real.max())


@dataclass(frozen=True)
class Settling:
    """The end of a settling run: the rest q, the time t and the number of right-hand-side calls; settled is
    False when T_MAX passed before the rest event."""

    q: np.ndarray
    t: float
    settled: bool
    n_calls: int


def settle(arm: Arm, K, K_D, q_d, u, q_start, t_max: float = T_MAX, model=None, method: str = "odeint") -> Settling:
    """Simulate (S1) from rest at q_start until at rest (module docstring).

    ``method="odeint"`` (default, fast): LSODA by scipy's ``odeint`` over windows of WINDOW s, the rest
    test at each window's end; ``"solve_ivp"``: LSODA by ``solve_ivp`` with the rest test as a terminal
    event (located to the step, about 5 times slower: solve_ivp returns to Python at every step)."""
    n = arm.n
    K, K_D = gain_matrix(K, n, "K"), gain_matrix(K_D, n, "K_D")
    q_d, u = checks.finite_vector(q_d, n, "q_d"), checks.finite_vector(u, n, "u")
    q_start = checks.finite_vector(q_start, n, "q_start")
    t_max = checks.positive(t_max, "t_max")
    if method not in ("odeint", "solve_ivp"):
        raise ValueError(f"method must be 'odeint' or 'solve_ivp', got {method!r}")
    model, data = pinocchio_arm(arm) if model is None else model
    bias, gains = K @ q_d + u, np.hstack([K, K_D])  # tau = bias - [K K_D] x
    calls = [0]

    def qdd(x):
        calls[0] += 1
        return pin.aba(model, data, x[:n], x[n:], bias - gains @ x)

    def rhs(_t, x):
        out = np.empty(2 * n)
        out[:n] = x[n:]
        out[n:] = qdd(x)
        return out

    def at_rest(_t, x):
        return max(math.hypot(*x[n:]) / V_REST, math.hypot(*qdd(x)) / A_REST) - 1.0

    at_rest.terminal, at_rest.direction = True, -1
    x = np.concatenate([q_start, np.zeros(n)])
    if at_rest(0.0, x) <= 0:
        return Settling(q_start.copy(), 0.0, True, calls[0])
    if method == "solve_ivp":
        sol = solve_ivp(rhs, (0.0, t_max), x, method="LSODA", rtol=RTOL, atol=ATOL, events=at_rest)
        if sol.status == -1:
            raise ValueError(f"the settling run failed: {sol.message}")
        if sol.t_events[0].size:
            return Settling(sol.y_events[0][0][:n].copy(), float(sol.t_events[0][0]), True, calls[0])
        return Settling(sol.y[:n, -1].copy(), float(sol.t[-1]), False, calls[0])
    t = 0.0
    while t < t_max:
        t_next = min(t + WINDOW, t_max)
        y, info = odeint(rhs, x, [t, t_next], rtol=RTOL, atol=ATOL, tfirst=True, full_output=True, mxstep=100_000)
        if info["message"] != "Integration successful.":
            raise ValueError(f"the settling run failed: {info['message']}")
        x, t = y[-1], t_next
        if at_rest(t, x) <= 0:
            return Settling(x[:n].copy(), t, True, calls[0])
    return Settling(x[:n].copy(), t, False, calls[0])


@dataclass(frozen=True)
class LearningRun:
    """The simulated learning: q[i], u[i] as in ``Iterates`` (q[0] = q_0, u[0] = u_0) and each run's end."""

    q: np.ndarray
    u: np.ndarray
    runs: tuple


def simulate_learning(arm: Arm, K_P, K_D, q_d, gamma: float, n_iterations: int, u_0=None, q_0=None) -> LearningRun:
    """The learning loop on the simulated robot (module docstring): N settling runs of (S1) with K = gamma K_P."""
    n = arm.n
    K_P = gain_matrix(K_P, n, "K_P")
    K = checks.positive(gamma, "gamma") * K_P
    q_d = checks.finite_vector(q_d, n, "q_d")
    N = checks.count(n_iterations, "n_iterations")
    u = np.zeros(n) if u_0 is None else checks.finite_vector(u_0, n, "u_0")
    q = q_d.copy() if q_0 is None else checks.finite_vector(q_0, n, "q_0")
    model = pinocchio_arm(arm)
    qs, us, runs = [q], [u], []
    for _ in range(N):
        run = settle(arm, K, K_D, q_d, u, q, model=model)
        if not run.settled:
            raise ValueError(f"K_D: iteration {len(runs) + 1} did not settle within {T_MAX} s")
        q = run.q
        u = K @ (q_d - q) + u
        qs.append(q)
        us.append(u)
        runs.append(run)
    return LearningRun(np.array(qs), np.array(us), tuple(runs))


def learning_errors(arm: Arm, iterates: Iterates, K_P, K_D, q_d, gamma: float) -> dict:
    """The simulated learning against the root finder's iterates: max_i ||q_i - q_i_sim||, max_i ||u_i - u_i_sim||,
    the longest run [s] and the total number of right-hand-side calls."""
    N = len(iterates.q) - 1
    run = simulate_learning(arm, K_P, K_D, q_d, gamma, N, iterates.u[0], iterates.q[0])
    return {"q": float(np.linalg.norm(run.q - iterates.q, axis=1).max()),
            "u": float(np.linalg.norm(run.u - iterates.u, axis=1).max()),
            "t_longest": max(r.t for r in run.runs), "n_calls": sum(r.n_calls for r in run.runs), "run": run}


def equilibrium_errors(arm: Arm, equilibria, K_P, K_D, q_d, delta: float = DELTA) -> dict:
    """The equilibria of (7) checked with Pinocchio alone (module docstring).

    Returns max residual ||K_P (q_d - q_e) + g_pin(q_d) - g_pin(q_e)||, the number of stability verdicts that
    disagree with Pinocchio's K_P + dg/dq, the largest distance from a stable q_e at which a run from
    q_e +- delta v ended, the smallest distance from an unstable q_e at which a run ended, and the largest
    distance of any run's end from the nearest equilibrium found."""
    n = arm.n
    K_P = gain_matrix(K_P, n, "K_P")
    q_d = checks.finite_vector(q_d, n, "q_d")
    delta = checks.positive(delta, "delta")
    model = pinocchio_arm(arm)
    g_d = pinocchio_gravity(*model, q_d)
    residual, disagree, returned, left, unlisted = 0.0, 0, 0.0, np.inf, 0.0
    found = [np.asarray(e.q if isinstance(e, RestPoint) else e, dtype=float) for e in equilibria]
    for e, q_e in zip(equilibria, found):
        residual = max(residual, float(np.linalg.norm(K_P @ (q_d - q_e) + g_d - pinocchio_gravity(*model, q_e))))
        H = K_P + pinocchio_gravity_jacobian(*model, q_e)
        w, V = np.linalg.eigh(0.5 * (H + H.T))
        stable = bool(w[0] > 0)
        if isinstance(e, RestPoint) and e.stable != stable:
            disagree += 1
        for sign in (1.0, -1.0):
            run = settle(arm, K_P, K_D, q_d, g_d, q_e + sign * delta * V[:, 0], model=model)
            if not run.settled:
                raise ValueError(f"K_D: a run near the equilibrium {q_e} did not settle within {T_MAX} s")
            distance = float(np.linalg.norm(run.q - q_e))
            if stable:
                returned = max(returned, distance)
            else:
                left = min(left, distance)
            unlisted = max(unlisted, min(float(np.linalg.norm(run.q - p)) for p in found))
    return {"residual": residual, "stability_disagreements": disagree, "stable_return": returned,
            "unstable_departure": float(left), "unlisted": unlisted}


def verify(arm: Arm, solution, K_P, K_D, q_d, gamma: float) -> dict:
    """Every check of a ``gravity_learning.solve`` result: ``gravity_errors`` (few samples), the learning
    experiment, the equilibria of (7), the steady state of PD by a run of (9) from q_d, and the contraction
    (19) and a posteriori (18) bounds on the iterates (largest ratio of ||q_i - q_d|| to its bound; <= 1 when they hold)."""
    from helpers.control.gravity_learning import a_posteriori_bounds, contraction_bounds, iterate_errors

    out = {"gravity": gravity_errors(arm, n_samples=20)}
    learning = learning_errors(arm, solution.iterates, K_P, K_D, q_d, gamma)
    out["learning"] = {k: v for k, v in learning.items() if k != "run"}
    out["equilibria"] = equilibrium_errors(arm, solution.equilibria, K_P, K_D, q_d)
    q_d = np.asarray(q_d, dtype=float)
    run = settle(arm, K_P, K_D, q_d, np.zeros(arm.n), q_d)
    out["steady_state"] = min(float(np.linalg.norm(run.q - s.q)) for s in solution.steady_states)
    e = iterate_errors(solution.iterates, q_d)[2:]
    tiny = 1e-12
    if np.isfinite(solution.rho) and e.size:
        out["contraction_ratio"] = float(np.max((e - tiny) / np.maximum(contraction_bounds(solution.iterates, q_d, solution.rho), tiny)))
    if e.size:
        out["a_posteriori_ratio"] = float(np.max((e - tiny) / np.maximum(a_posteriori_bounds(arm, solution.iterates, K_P, gamma), tiny)))
    return out
