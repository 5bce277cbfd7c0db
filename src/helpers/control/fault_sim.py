"""Closed-loop simulation of the PR robot (or any ``RobotModel``) with an actuator fault.

The plant is the model (14) with the fault subtracted from the commanded force,

    M(q) qdd + c(q, qd) + g(q) = u - u_f(t),

under PD control with gravity compensation, u = K_P (q_d - q) - K_D qd + g(q). The controller is
modelled as continuous (much faster than the dynamics); the measurements q, qd and the command u
are *sampled* (1 kHz by default), as the residual of ``helpers.control.residual`` would receive them.
``scipy.integrate.solve_ivp`` integrates piecewise between the fault's corners (onset, end of a
ramp), so the integration never steps across a discontinuity.

``simulate_lsoda`` is the slider panel's fast path for the same closed loop (PD + gravity
compensation): the vector field and its Jacobian written as C once (``helpers.robots.codegen``), LSODA
run by scipy's ``odeint`` on the same segments and at the same tolerances, and the sampled
command evaluated on all samples at once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.integrate import odeint, solve_ivp

from helpers.robots.checks import count, finite_array, finite_number, finite_vector, nonnegative, positive, positive_vector
from helpers.robots.lagrange import RobotModel

SHAPES = ("none", "step", "ramp", "sinusoid")


@dataclass(frozen=True)
class Fault:
    """u_f on one joint: zero before ``onset``, then a step, a ramp or a sinusoid of amplitude ``size``.

    step:      u_f = size                                      (t >= onset)
    ramp:      u_f = size * min((t - onset) / rise, 1)         (reaches ``size`` after ``rise`` s)
    sinusoid:  u_f = size * sin(2 pi frequency (t - onset))
    """

    shape: str = "step"
    size: float = 2.0
    onset: float = 0.0
    joint: int = 0
    rise: float = 1.0
    frequency: float = 1.0

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise ValueError(f"fault shape must be one of {SHAPES}, got {self.shape!r}")
        finite_number(self.size, "fault size")
        nonnegative(self.onset, "fault onset")
        positive(self.rise, "fault rise")
        positive(self.frequency, "fault frequency")
        count(self.joint, "fault joint", minimum=0)

    def value(self, t):
        """The scalar u_f(t) (numpy arrays accepted; every t finite)."""
        t = finite_array(t, "t")
        tau = t - self.onset
        on = tau >= 0
        if self.shape == "none":
            shape = np.zeros_like(t)
        elif self.shape == "step":
            shape = np.ones_like(t)
        elif self.shape == "ramp":
            shape = np.clip(tau / self.rise, 0.0, 1.0)
        else:
            shape = np.sin(2 * np.pi * self.frequency * tau)
        return np.where(on, self.size * shape, 0.0)

    def value_at(self, t: float) -> float:
        """``value`` for one time t, with ``math`` (the integrator's inner loop)."""
        tau = t - self.onset
        if self.shape == "none" or tau < 0:
            return 0.0
        if self.shape == "step":
            return self.size
        if self.shape == "ramp":
            return self.size * min(tau / self.rise, 1.0)
        return self.size * math.sin(2 * math.pi * self.frequency * tau)

    def vector(self, t, n: int) -> np.ndarray:
        """u_f(t) as an n-vector (nonzero only on ``joint``)."""
        if not 0 <= self.joint < n:
            raise ValueError(f"fault joint {self.joint} does not exist on a {n}-joint robot")
        uf = np.zeros(n)
        uf[self.joint] = self.value(t)
        return uf

    def corners(self) -> list[float]:
        """Times where u_f is not smooth (the integrator stops there)."""
        if self.shape == "none":
            return []
        return [self.onset, self.onset + self.rise] if self.shape == "ramp" else [self.onset]


@dataclass(frozen=True)
class PDGravity:
    """u = K_P (q_d - q) - K_D qd + g(q): PD with gravity compensation (diagonal gains)."""

    q_d: tuple
    Kp: tuple
    Kd: tuple

    def __post_init__(self):
        q_d = finite_vector(self.q_d, None, "q_d")
        positive_vector(self.Kp, q_d.size, "Kp")
        positive_vector(self.Kd, q_d.size, "Kd")

    def __call__(self, model: RobotModel, values, q, qd) -> np.ndarray:
        q_d, Kp, Kd = (np.asarray(x, dtype=float) for x in (self.q_d, self.Kp, self.Kd))
        return Kp * (q_d - q) - Kd * qd + model.g_num(q, values)


@dataclass(frozen=True)
class Simulation:
    """Sampled signals: t (N,), and q, qd, u (commanded), u_f (the fault) of shape (N, n)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    u: np.ndarray
    u_f: np.ndarray



def _checked_run(model: RobotModel, control, fault: Fault, q0, qd0, t_final: float, rate: float, rtol: float, atol: float):
    """The checked initial state and the sample times 0, 1/rate, ..., t_final of a simulation."""
    q0, qd0 = model.checked_vector(q0, "q0"), model.checked_vector(qd0, "qd0")
    t_final, rate = positive(t_final, "t_final"), positive(rate, "rate")
    positive(rtol, "rtol"), positive(atol, "atol")
    fault.vector(0.0, model.n)  # checks the joint index
    if isinstance(control, PDGravity) and len(control.q_d) != model.n:
        raise ValueError(f"control: q_d, Kp and Kd need {model.n} entries for this robot, got {len(control.q_d)}")
    return q0, qd0, np.arange(int(round(t_final * rate)) + 1) / rate

def _edges(fault: Fault, t: np.ndarray, rate: float) -> list[float]:
    """0, the fault's corners inside the run, t_final: the segments the integrator runs on.

    A corner within 1e-6 of a sample is moved onto that sample (k / rate, the very float of ``t``):
    onset + rise computed in floats (1.18 + 1.0 = 2.1799999999999997) would otherwise leave a segment
    of 4e-16 s before the sample 2.18, on which LSODA fails.
    """
    corners = []
    for c in fault.corners():
        k = round(c * rate)
        c = k / rate if abs(c * rate - k) < 1e-6 else c
        if 0.0 < c < t[-1]:
            corners.append(c)
    return [0.0] + corners + [float(t[-1])]


def simulate(model: RobotModel, values, control, fault: Fault, q0, qd0, t_final: float, rate: float = 1000.0,
             rtol: float = 1e-10, atol: float = 1e-12) -> Simulation:
    """Integrate M qdd + c + g = u - u_f from (q0, qd0) and sample the signals at ``rate`` Hz."""
    n = model.n
    q0, qd0, t = _checked_run(model, control, fault, q0, qd0, t_final, rate, rtol, atol)

    def qdd(tk, x):
        q, qd = x[:n], x[n:]
        u = control(model, values, q, qd)
        return np.concatenate([qd, model.forward_dynamics(q, qd, u - fault.vector(tk, n), values)])

    edges = _edges(fault, t, rate)
    x = np.concatenate([q0, qd0])
    states = [x[:, None]]
    for a, b in zip(edges[:-1], edges[1:]):
        sol = solve_ivp(qdd, (a, b), x, method="DOP853", dense_output=True, rtol=rtol, atol=atol)
        if not sol.success:
            raise ValueError(f"the simulation failed: {sol.message}")
        x = sol.y[:, -1]
        states.append(sol.sol(t[(t > a) & (t <= b)]))
    X = np.concatenate(states, axis=1).T
    q, qd = X[:, :n], X[:, n:]
    u = np.array([control(model, values, qk, qdk) for qk, qdk in zip(q, qd)])
    u_f = np.array([fault.vector(tk, n) for tk in t])
    return Simulation(t, q, qd, u, u_f)


# ---------------------------------------------------------------------------------------------------
# The fast path of the slider panel: the same closed loop, compiled, integrated by odeint (LSODA)
# ---------------------------------------------------------------------------------------------------
def pd_gravity_field(model: RobotModel) -> tuple[sp.Matrix, tuple, tuple]:
    """xdot = (qd, M^{-1}(u - u_f - c - g)) with u = K_P (q_d - q) - K_D qd + g(q) (``PDGravity``), symbolic.

    Returns f and its arguments: (q, qd, u_f) (what changes in time) and (params, K_P, K_D, q_d).
    """
    n = model.n
    u_f, Kp, Kd, q_d = (sp.symbols(f"{name}1:{n + 1}", real=True) for name in ("u_f", "K_P", "K_D", "q_d"))
    q, qd = sp.Matrix(model.q), sp.Matrix(model.qd)
    u = sp.diag(*Kp) * (sp.Matrix(q_d) - q) - sp.diag(*Kd) * qd + model.g
    qdd = model.M.LUsolve(u - sp.Matrix(u_f) - model.c - model.g)
    f = sp.Matrix([*qd, *qdd])
    return f, (*model.q, *model.qd, *u_f), (*model.params, *Kp, *Kd, *q_d)


_BUILT: dict[tuple[str, int], tuple[RobotModel, object]] = {}  # (what, id(model)) -> (model, numeric function)


def _once(what: str, model: RobotModel, build):
    """build(model), made once per model (RobotModel is not hashable: kept by identity)."""
    key = (what, id(model))
    if key not in _BUILT or _BUILT[key][0] is not model:
        _BUILT[key] = (model, build(model))
    return _BUILT[key][1]


def _compiled_pd_gravity(model: RobotModel):
    """(f, df/dx) of ``pd_gravity_field`` as compiled C (codegen), or None without a C compiler."""
    from helpers.robots.codegen import CompiledMatrix

    def build(model):
        f, moving, fixed = pd_gravity_field(model)
        x = moving[:2 * model.n]
        try:
            return CompiledMatrix(f, (moving, fixed)), CompiledMatrix(f.jacobian(x), (moving, fixed))
        except (RuntimeError, OSError):
            return None

    return _once("pd_gravity", model, build)


def _vectorized_g(model: RobotModel):
    return _once("g", model, lambda m: sp.lambdify((m.q, m.params), list(m.g), modules="numpy", cse=True))


def command_along(model: RobotModel, values, control: PDGravity, q, qd) -> np.ndarray:
    """u_k = K_P (q_d - q_k) - K_D qd_k + g(q_k) on all samples at once (q, qd of shape (N, n))."""
    q, qd = np.atleast_2d(finite_array(q, "q")), np.atleast_2d(finite_array(qd, "qd"))
    if q.shape != qd.shape or q.shape[1] != model.n:
        raise ValueError(f"q and qd must both have shape (N, {model.n}), got {q.shape}, {qd.shape}")
    g = _vectorized_g(model)(q.T, model.param_values(values))
    g = np.stack(np.broadcast_arrays(*g, q[:, 0]), axis=1)[:, :model.n]
    q_d, Kp, Kd = (np.asarray(v, dtype=float) for v in (control.q_d, control.Kp, control.Kd))
    return Kp * (q_d - q) - Kd * qd + g


def simulate_lsoda(model: RobotModel, values, control: PDGravity, fault: Fault, q0, qd0, t_final: float,
                   rate: float = 1000.0, rtol: float = 1e-10, atol: float = 1e-12) -> Simulation:
    """``simulate`` for ``PDGravity`` control, fast: compiled field and Jacobian, ``odeint`` between the corners.

    Same model, segments, samples and tolerances as ``simulate`` (which runs DOP853); without a C
    compiler, or for another control law, it is ``simulate`` itself.
    """
    compiled = _compiled_pd_gravity(model) if isinstance(control, PDGravity) else None
    if compiled is None:
        return simulate(model, values, control, fault, q0, qd0, t_final, rate, rtol, atol)
    n = model.n
    q0, qd0, t = _checked_run(model, control, fault, q0, qd0, t_final, rate, rtol, atol)
    fixed = [*model.param_values(values), *control.Kp, *control.Kd, *control.q_d]
    f, df = (m.bind_rest(fixed, flat=True) for m in compiled)
    moving = np.zeros(3 * n)  # (q, qd, u_f) at the time of the call
    fault_index, value_at = 2 * n + fault.joint, fault.value_at

    def field(x, tk):
        moving[:2 * n] = x
        moving[fault_index] = value_at(tk)
        return f(moving)

    def jacobian(x, tk):
        moving[:2 * n] = x
        moving[fault_index] = value_at(tk)
        return df(moving)

    edges = _edges(fault, t, rate)
    x = np.concatenate([q0, qd0])
    states = [x[None, :]]
    for a, b in zip(edges[:-1], edges[1:]):
        inside = t[(t > a) & (t <= b)]
        times = np.concatenate([[a], inside]) if inside.size == 0 or inside[-1] == b else np.concatenate([[a], inside, [b]])
        X, info = odeint(field, x, times, Dfun=jacobian, rtol=rtol, atol=atol, full_output=True, mxstep=100_000, tcrit=[b])
        if info["message"] != "Integration successful.":
            raise ValueError(f"the simulation failed: {info['message']}")
        x = X[-1]
        states.append(X[1:1 + inside.size])
    X = np.concatenate(states, axis=0)
    q, qd = X[:, :n], X[:, n:]
    u_f = np.zeros((t.size, n))
    u_f[:, fault.joint] = fault.value(t)
    return Simulation(t, q, qd, command_along(model, values, control, q, qd), u_f)
