"""Closed-loop simulation of the planar 2R arm (``robots.two_link``) sliding on an elastic line surface under
the hybrid force/velocity law of ``control.hybrid`` (eqs. (5)-(6)), and under the pure kinematic command (9).

**The elastic surface.** The true surface (``Surface``: o, t, n) is a spring of stiffness k_e along n,
frictionless (no force along t): with x_n = n.(p - o) the penetration is -x_n, and the force the robot
applies on the surface is

    f_base = k_e min(x_n, 0) n          (f_n = k_e x_n in contact, 0 off it; robot on surface),

the surface pushing back with -f_base, so that the arm obeys M qdd + c + g = tau - J^T f_base.

**The controller** uses the task frame of the surface rotated by delta (0: the true frame): R' = R(alpha +
delta), J_t' = R'^T J, and measures f' = R'^T f_base exactly; law (5)-(6) gives tau from (q, qd, f').
The state (q, qd) is integrated by ``solve_ivp`` (LSODA, which switches to a stiff method if the
contact makes it stiff). The run reports the true task-frame velocity and force, to be compared with
the commanded v_t, f_n (delta = 0) or with the closed form (8) (delta != 0).

**The kinematic run** integrates qd = J_t'^{-1} S_v v_d (ideal velocity control, no dynamics), and records
the surface's force along the path, to be compared with (9).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from helpers.control import hybrid as hy
from helpers.robots import checks, two_link


@dataclass
class HybridRun:
    t: np.ndarray
    q: np.ndarray          # (N, 2)
    qd: np.ndarray
    p: np.ndarray          # end-effector positions (N, 2), frame 0
    x_n: np.ndarray        # true normal coordinate n.(p - o)
    v: np.ndarray          # true task-frame velocity (xd_t, xd_n) (N, 2)
    f_n: np.ndarray        # true normal force, robot on surface (N,): k_e min(x_n, 0)


def configuration_on_surface(lengths, surface: hy.Surface, s: float = 0.0, elbow: int = 1, depth: float = 0.0) -> np.ndarray:
    """q with p(q) = o + s t - depth n (on the surface for depth = 0), by the 2R's inverse kinematics."""
    s, depth = checks.finite_number(s, "s"), checks.nonnegative(depth, "depth")
    return two_link.inverse_kinematics(surface.o + s * surface.t - depth * surface.n, lengths, elbow)


def _wall_force(surface: hy.Surface, k_e: float, p) -> np.ndarray:
    """f_base = k_e min(n.(p - o), 0) n (module docstring)."""
    n = surface.n
    return k_e * min(float(n @ (p - surface.o)), 0.0) * n


def _run(sol, lengths, surface, k_e) -> HybridRun:
    q, qd = sol.y[:2].T, sol.y[2:].T if sol.y.shape[0] == 4 else None
    p = np.array([hy.position(a, lengths) for a in q])
    x_n = (p - surface.o) @ surface.n
    if qd is None:
        qd = np.full_like(q, np.nan)
        v = np.full_like(q, np.nan)
    else:
        v = np.array([surface.R.T @ (hy.jacobian_unchecked(a, lengths) @ b) for a, b in zip(q, qd)])
    return HybridRun(sol.t, q, qd, p, x_n, v, k_e * np.minimum(x_n, 0.0))


def simulate_hybrid(lengths, values: dict, surface: hy.Surface, k_e: float, gains: hy.HybridGains, v_t: float,
                    f_n: float, q0, t_final: float, delta: float = 0.0, samples: int = 201,
                    method: str = "LSODA", rtol: float = 1e-9, atol: float = 1e-11) -> HybridRun:
    """The closed loop of the module docstring from rest at q0 (e.g. ``configuration_on_surface``)."""
    lengths = tuple(checks.positive_vector(lengths, 2, "lengths"))
    q0 = checks.finite_vector(q0, 2, "q0")
    k_e, t_final = checks.positive(k_e, "k_e"), checks.positive(t_final, "t_final")
    samples = checks.count(samples, "samples", 2)
    if not isinstance(gains, hy.HybridGains):
        raise ValueError(f"gains must be HybridGains, got {type(gains).__name__}")
    f_n = checks.finite_number(f_n, "f_n")
    if not f_n < 0:
        raise ValueError(f"f_n must be < 0 (the robot pushes on the surface, against n), got {f_n!r}")
    v_d, f_d = hy.desired_vectors(v_t, f_n, 2)
    frame = surface.rotated(hy.misalignment(delta))
    R = frame.R
    S_v, S_f = hy.selection_matrices(2)
    mo = two_link.model()
    M_of, c_of, g_of = mo.M_function(values), mo.c_function(values), mo.g_function(values)
    L = np.array(lengths)

    def rhs(_t, y):
        q, qd = y[:2], y[2:]
        J = hy.jacobian_unchecked(q, L)
        f_base = _wall_force(surface, k_e, hy.position(q, L))
        M, c, g = M_of(q), c_of(q, qd), g_of(q)
        J_t = R.T @ J
        f = R.T @ f_base                                    # the sensor, in the controller's frame
        a = hy.hybrid_input(J_t @ qd, f, v_d, f_d, S_v, S_f, gains)
        tau = hy.hybrid_torque(M, c, g, J_t, R.T @ hy.jacobian_dot_qd_unchecked(q, qd, L), f, a)
        return np.concatenate([qd, np.linalg.solve(M, tau - J.T @ f_base - c - g)])

    times = np.linspace(0.0, t_final, samples)
    sol = solve_ivp(rhs, (0.0, t_final), np.concatenate([q0, np.zeros(2)]), method=method, t_eval=times,
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"the hybrid simulation failed: {sol.message}")
    return _run(sol, L, surface, k_e)


def simulate_kinematic(lengths, surface: hy.Surface, k_e: float, v_t: float, q0, t_final: float, delta: float = 0.0,
                       samples: int = 201, rtol: float = 1e-10, atol: float = 1e-12) -> HybridRun:
    """qd = J_t'^{-1} S_v v_d with the frame rotated by delta (eq. (9)), from q0; the force of the elastic surface
    along the path (qd and v of the run are NaN: only the path is integrated)."""
    lengths = np.array(checks.positive_vector(lengths, 2, "lengths"))
    q0 = checks.finite_vector(q0, 2, "q0")
    k_e, t_final = checks.positive(k_e, "k_e"), checks.positive(t_final, "t_final")
    v_d, _ = hy.desired_vectors(v_t, -1.0, 2)
    R = surface.rotated(hy.misalignment(delta)).R
    S_v, _ = hy.selection_matrices(2)
    rhs = lambda _t, q: np.linalg.solve(R.T @ hy.jacobian_unchecked(q, lengths), S_v @ v_d)  # noqa: E731
    sol = solve_ivp(rhs, (0.0, t_final), q0, method="DOP853", t_eval=np.linspace(0.0, t_final, samples),
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"the kinematic simulation failed: {sol.message}")
    return _run(sol, lengths, surface, k_e)


def check_hybrid(run: HybridRun, v_t: float, f_n: float, delta: float = 0.0, gains: hy.HybridGains | None = None,
                 window: float = 0.1) -> dict:
    """The reached sliding velocity and normal force (means over the last ``window`` fraction of the run)
    against the commanded ones (delta = 0) or the closed form (8) (delta != 0, ``gains`` needed); also their
    spread over the window (small when the run has settled). Returns the reached values and the errors."""
    v_t, f_n, delta = checks.finite_number(v_t, "v_t"), checks.finite_number(f_n, "f_n"), hy.misalignment(delta)
    window = checks.positive(window, "window")
    k = max(1, int(math.ceil(window * run.t.size)))
    v_reached, f_reached = float(np.mean(run.v[-k:, 0])), float(np.mean(run.f_n[-k:]))
    if delta == 0.0:
        v_want, f_want, vn_want = v_t, f_n, 0.0
    else:
        if gains is None:
            raise ValueError("gains are needed for the closed form (8) of a misaligned frame")
        ss = hy.misaligned_steady_state(v_t, f_n, delta, gains)
        v_want, f_want, vn_want = ss.v_t, ss.f_n, ss.v_n
    return {"v_t reached": v_reached, "f_n reached": f_reached, "v_t expected": v_want, "f_n expected": f_want,
            "v_t error": abs(v_reached - v_want), "f_n error": abs(f_reached - f_want),
            "v_n error": abs(float(np.mean(run.v[-k:, 1])) - vn_want),
            "spread": float(max(np.ptp(run.v[-k:, 0]), np.ptp(run.f_n[-k:]) / max(abs(f_n), 1.0)))}
