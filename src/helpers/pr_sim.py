"""Closed-loop simulation of the PR robot (or any ``RobotModel``) with an actuator fault.

The plant is the model (14) with the fault subtracted from the commanded force,

    M(q) qdd + c(q, qd) + g(q) = u - u_f(t),

under PD control with gravity compensation, u = K_P (q_d - q) - K_D qd + g(q). The controller is
modelled as continuous (much faster than the dynamics); the measurements q, qd and the command u
are *sampled* (1 kHz by default), as the residual of ``helpers.residual`` would receive them.
``scipy.integrate.solve_ivp`` integrates piecewise between the fault's corners (onset, end of a
ramp), so the integration never steps across a discontinuity.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .lagrange import RobotModel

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
        for name in ("size", "onset", "rise", "frequency"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"fault {name} must be finite")
        if self.onset < 0 or self.rise <= 0 or self.frequency <= 0:
            raise ValueError("fault onset must be >= 0, rise and frequency > 0")

    def value(self, t):
        """The scalar u_f(t) (numpy arrays accepted)."""
        t = np.asarray(t, dtype=float)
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


def simulate(model: RobotModel, values, control, fault: Fault, q0, qd0, t_final: float, rate: float = 1000.0,
             rtol: float = 1e-10, atol: float = 1e-12) -> Simulation:
    """Integrate M qdd + c + g = u - u_f from (q0, qd0) and sample the signals at ``rate`` Hz."""
    n = model.n
    q0, qd0 = model.checked_vector(q0, "q0"), model.checked_vector(qd0, "qd0")
    if not (np.isfinite(t_final) and t_final > 0 and np.isfinite(rate) and rate > 0):
        raise ValueError(f"t_final and rate must be positive, got {t_final}, {rate}")
    fault.vector(0.0, n)  # checks the joint index
    t = np.arange(int(round(t_final * rate)) + 1) / rate

    def qdd(tk, x):
        q, qd = x[:n], x[n:]
        u = control(model, values, q, qd)
        return np.concatenate([qd, model.forward_dynamics(q, qd, u - fault.vector(tk, n), values)])

    edges = [0.0] + [c for c in fault.corners() if 0.0 < c < t[-1]] + [t[-1]]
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
