"""Simulation of the elastic-joint robot under motor PD (2)-(4), with scipy ``solve_ivp``.

sympy derives once: ``ElasticSimulator`` lambdifies the closed-loop vector field xdot = f(x) of
``elastic_pd.closed_loop`` (the very field of the proof),

    qdd     = M(q)^{-1} (-S(q, qd) qd - g(q) - K (q - theta))
    thetadd = B_m^{-1} (u - K (theta - q)),   u = K_P (theta_d - theta) - K_D theta_dot + u_0,

and V(x); the right-hand side the integrator calls is numbers only. u_0 is a constant torque: the
gravity compensation g(q_d), zero in the exam. M^{-1} is written as adj(M)/det(M), fine for the
small n of this book.

``simulate`` (``solve_ivp``) serves the notebook's checks. ``simulate_lsoda`` is the slider panel's
fast path for the same field: f(x) and its exact Jacobian df/dx written as C (``helpers.robots.codegen``,
compiled once) and LSODA run by scipy's ``odeint``, the same ODEPACK integrator as
``solve_ivp(method="LSODA")`` without a Python loop per step.
"""
import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from scipy.integrate import odeint, solve_ivp

from helpers.robots.checks import count, finite_number, finite_vector, positive, positive_vector
from helpers.robots.elastic import ElasticJointRobot
from helpers.control.elastic_pd import PDGains, closed_loop, lyapunov_gravity, pd_law


class ElasticSimulator:
    """The numeric closed loop of one symbolic ``ElasticJointRobot`` (lambdified once, reused for any gains)."""

    def __init__(self, robot: ElasticJointRobot):
        self.robot = robot
        n = robot.n
        gains = PDGains.symbolic(n)
        u_0 = tuple(sp.symbols(f"u_0_1:{n + 1}", real=True))
        args = (robot.state, robot.params, gains.params, u_0)
        f = closed_loop(robot, gains, u_0)
        V_g = lyapunov_gravity(robot, gains, robot.U, sp.Matrix(u_0))  # = V when U = 0 and u_0 = 0
        self._f = sp.lambdify(args, list(f), modules="math", cse=True)
        self._V = sp.lambdify(args, V_g, modules="numpy", cse=True)
        self._g = sp.lambdify((robot.q, robot.params), list(robot.links.g), modules="math", cse=True)
        dg = robot.links.g.jacobian(robot.q)
        self._dg = sp.lambdify((robot.q, robot.params), [dg[i, j] for i in range(n) for j in range(n)], modules="numpy", cse=True)
        self._field_args, self._field = args, f
        self._params = tuple(robot.params)  # built by sympy: once, not per slider move
        self._compiled = None

    def compiled_field(self):
        """(f, df/dx) of the closed loop as compiled C (``codegen.CompiledMatrix``), built on first use; None without a C compiler."""
        if self._compiled is None:
            from helpers.robots.codegen import CompiledMatrix

            try:
                f = sp.Matrix(self._field)
                self._compiled = (CompiledMatrix(f, self._field_args), CompiledMatrix(f.jacobian(self.robot.state), self._field_args))
            except (RuntimeError, OSError):
                self._compiled = False
        return self._compiled or None

    def parameter_vector(self, values: dict) -> np.ndarray:
        """The robot's parameters (link data, K, B_m) in ``robot.params`` order, from a dict by symbol or name."""
        out = []
        for s in self._params:
            v = values.get(s, values.get(s.name)) if isinstance(values, dict) else None
            if v is None:
                raise ValueError(f"values: missing value for the parameter {s.name}")
            out.append(finite_number(v, f"parameter {s.name}"))
        p = np.array(out)
        n = self.robot.n
        positive_vector(p[-2 * n:-n], n, "K")
        positive_vector(p[-n:], n, "B_m")
        return p

    def gravity(self, q, values: dict) -> np.ndarray:
        """g(q) of the links, numeric."""
        return np.array(self._g(list(finite_vector(q, self.robot.n, "q")), list(self.parameter_vector(values))), dtype=float)

    def closed_loop(self, values: dict, K_P, K_D, theta_d, u_0=None) -> "NumericClosedLoop":
        n = self.robot.n
        return NumericClosedLoop(
            self, self.parameter_vector(values), positive_vector(K_P, n, "K_P"), positive_vector(K_D, n, "K_D"),
            finite_vector(theta_d, n, "theta_d"), np.zeros(n) if u_0 is None else finite_vector(u_0, n, "u_0"),
        )


@dataclass
class NumericClosedLoop:
    """xdot = f(x) for given numbers: robot parameters p, gains K_P, K_D (diagonals), theta_d and u_0."""

    sim: ElasticSimulator
    p: np.ndarray
    K_P: np.ndarray
    K_D: np.ndarray
    theta_d: np.ndarray
    u_0: np.ndarray
    B_m: np.ndarray = field(init=False, repr=False)
    K: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        n = self.sim.robot.n
        self.K, self.B_m = self.p[-2 * n:-n], self.p[-n:]
        self._p, self._gp, self._u = list(self.p), list(np.concatenate([self.K_P, self.K_D, self.theta_d])), list(self.u_0)

    @property
    def n(self) -> int:
        return self.sim.robot.n

    def split(self, x):
        """(q, theta, qd, theta_dot) from x (last axis)."""
        n = self.n
        return x[..., :n], x[..., n:2 * n], x[..., 2 * n:3 * n], x[..., 3 * n:]

    def torque(self, x) -> np.ndarray:
        """u = K_P (theta_d - theta) - K_D theta_dot + u_0."""
        _, theta, _, theta_dot = self.split(x)
        return pd_law(theta, theta_dot, self.theta_d, np.diag(self.K_P), np.diag(self.K_D)) + self.u_0

    def rhs(self, t, x) -> np.ndarray:
        """f(x) = (qd, theta_dot, qdd, thetadd) of the closed loop (2)-(4)."""
        return np.array(self.sim._f(x.tolist(), self._p, self._gp, self._u))

    def compiled_rhs(self):
        """(f(x), df/dx(x)) for these numbers, by the compiled C (vectors flat, for odeint); None without a compiler."""
        compiled = self.sim.compiled_field()
        if compiled is None:
            return None
        rest = (self.p, np.array(self._gp), self.u_0)
        return tuple(g.bind_rest(*rest, flat=True) for g in compiled)

    def V(self, x) -> np.ndarray:
        """V(x) of the proof, plus U(q) - theta^T u_0 when there is gravity or a constant torque (V_g); x: (..., 4n)."""
        x = np.asarray(x, dtype=float)
        V = self.sim._V(np.moveaxis(x, -1, 0), self._p, self._gp, self._u)
        return np.broadcast_to(np.asarray(V, dtype=float), x.shape[:-1]).copy()

    def V_dot(self, x) -> np.ndarray:
        """The proof's claim: Vdot = -theta_dot^T K_D theta_dot."""
        _, _, _, theta_dot = self.split(np.asarray(x, dtype=float))
        return -np.sum(self.K_D * theta_dot**2, axis=-1)


@dataclass
class Trajectory:
    """A simulated motion on the grid t: the states x (len(t), 4n), V(t) and the claimed Vdot(t)."""

    t: np.ndarray
    x: np.ndarray
    V: np.ndarray
    V_dot: np.ndarray
    loop: NumericClosedLoop

    @property
    def q(self):
        return self.loop.split(self.x)[0]

    @property
    def theta(self):
        return self.loop.split(self.x)[1]

    def error(self) -> np.ndarray:
        """max_i max(|q_i - theta_di|, |theta_i - theta_di|) at each time: the distance to x_e in positions."""
        ref = self.loop.theta_d
        return np.maximum(np.abs(self.q - ref).max(axis=1), np.abs(self.theta - ref).max(axis=1))


def simulate(loop: NumericClosedLoop, x0, t_final: float, n_points: int = 2001,
             rtol: float = 1e-9, atol: float = 1e-12, method: str = "DOP853") -> Trajectory:
    """Integrate the closed loop from x0 over [0, t_final] with ``solve_ivp``; sample on n_points times."""
    x0, t_final = finite_vector(x0, 4 * loop.n, "x0"), positive(t_final, "t_final")
    n_points, rtol, atol = count(n_points, "n_points", minimum=2), positive(rtol, "rtol"), positive(atol, "atol")
    t = np.linspace(0.0, t_final, n_points)
    sol = solve_ivp(loop.rhs, (0.0, t_final), x0, method=method, t_eval=t, rtol=rtol, atol=atol)
    if not sol.success:
        raise ValueError(f"the integration failed: {sol.message}")
    x = sol.y.T
    return Trajectory(t, x, loop.V(x), loop.V_dot(x), loop)


def simulate_lsoda(loop: NumericClosedLoop, x0, t_final: float, n_points: int = 401,
                   rtol: float = 1e-6, atol: float = 1e-8) -> Trajectory:
    """``simulate(..., method="LSODA")``, fast: the compiled field and exact Jacobian, integrated by ``odeint``.

    Without a C compiler it is ``simulate`` itself.
    """
    x0, t_final = finite_vector(x0, 4 * loop.n, "x0"), positive(t_final, "t_final")
    n_points, rtol, atol = count(n_points, "n_points", minimum=2), positive(rtol, "rtol"), positive(atol, "atol")
    fast = loop.compiled_rhs()
    if fast is None:
        return simulate(loop, x0, t_final, n_points, rtol=rtol, atol=atol, method="LSODA")
    f, df_dx = fast
    t = np.linspace(0.0, t_final, n_points)
    x, info = odeint(lambda x, _t: f(x), x0, t, Dfun=lambda x, _t: df_dx(x), rtol=rtol, atol=atol,
                     full_output=True, mxstep=100_000)
    if info["message"] != "Integration successful.":
        raise ValueError(f"the integration failed: {info['message']}")
    return Trajectory(t, x, loop.V(x), loop.V_dot(x), loop)


def settling_time(t, error, band: float) -> float:
    """The first time after which ``error`` stays within ``band`` (inf if it is still outside at the end)."""
    band = positive(band, "band")
    t = finite_vector(t, None, "t")
    error = finite_vector(error, t.size, "error")
    outside = np.nonzero(error > band)[0]
    if outside.size == 0:
        return float(t[0])
    last = outside[-1]
    return math.inf if last == len(t) - 1 else float(t[last + 1])


def gravity_compensated_reference(sim: ElasticSimulator, values: dict, q_d) -> tuple[np.ndarray, np.ndarray]:
    """For a desired link position q_d under gravity: theta_d = q_d + K^{-1} g(q_d) and u_0 = g(q_d).

    Then (q_d, theta_d, 0, 0) solves the equilibrium equations g(q) + K (q - theta) = 0 and
    K (theta - q) = K_P (theta_d - theta) + u_0, whatever K_P.
    """
    n = sim.robot.n
    q_d = finite_vector(q_d, n, "q_d")
    p = sim.parameter_vector(values)
    g_d = sim.gravity(q_d, values)
    return q_d + g_d / p[-2 * n:-n], g_d


def gravity_gain_margin(sim: ElasticSimulator, values: dict, K_P, n_grid: int = 121) -> tuple[float, float]:
    """(lambda_min(A), alpha) with A = [[K, -K], [-K, K + K_P]] and alpha = max_q ||dg/dq||_2.

    When lambda_min(A) > alpha the potential part of V_g is strictly convex in (q, theta), so the
    equilibrium of PD + constant gravity compensation is unique (Tomei, 1991). For revolute joints
    g(q) is 2*pi-periodic, and alpha is the maximum over an n_grid^n grid of one period of the
    spectral norm of the symbolic Jacobian dg/dq.
    """
    n = sim.robot.n
    n_grid = count(n_grid, "n_grid", minimum=2)
    p = sim.parameter_vector(values)
    K, K_P = np.diag(p[-2 * n:-n]), np.diag(positive_vector(K_P, n, "K_P"))
    A = np.block([[K, -K], [-K, K + K_P]])
    grid = np.meshgrid(*[np.linspace(-np.pi, np.pi, n_grid)] * n, indexing="ij")
    q = [g.ravel() for g in grid]
    entries = np.broadcast_arrays(*sim._dg(q, list(p)), q[0])[:-1]
    J = np.stack(entries, axis=-1).reshape(-1, n, n)
    alpha = np.linalg.norm(J, ord=2, axis=(1, 2)).max()
    return float(np.linalg.eigvalsh(A)[0]), float(alpha)


def gravity_equilibrium(sim: ElasticSimulator, values: dict, K_P, theta_d, u_0=None, q0=None) -> tuple[np.ndarray, np.ndarray]:
    """The rest point (q_e, theta_e) of PD (+ a constant torque u_0) under gravity.

    It solves g(q) + K (q - theta) = 0 and K (theta - q) = K_P (theta_d - theta) + u_0. The second
    gives theta = (K + K_P)^{-1} (K q + K_P theta_d + u_0); the first is then n equations in q,

        g(q) + K q - K (K + K_P)^{-1} (K q + K_P theta_d + u_0) = 0,

    solved by scipy ``root`` (hybr) from q0 (default theta_d) and polished by Newton steps, with the
    Jacobian dg/dq + K - K (K + K_P)^{-1} K. Unique when lambda_min(A) > alpha (``gravity_gain_margin``). A ValueError
    if the iteration does not converge.
    """
    from scipy.optimize import root

    n = sim.robot.n
    p = sim.parameter_vector(values)
    k, k_P = p[-2 * n:-n], positive_vector(K_P, n, "K_P")
    theta_d = finite_vector(theta_d, n, "theta_d")
    u_0 = np.zeros(n) if u_0 is None else finite_vector(u_0, n, "u_0")
    q0 = theta_d if q0 is None else finite_vector(q0, n, "q0")
    w = k / (k + k_P)  # K (K + K_P)^{-1}, diagonal

    def theta_of(q):
        return (k * q + k_P * theta_d + u_0) / (k + k_P)

    def residual(q):
        return np.array(sim._g(list(q), list(p)), dtype=float) + k * q - k * theta_of(q)

    def jacobian(q):
        dg = np.array(sim._dg(list(q), list(p)), dtype=float).reshape(n, n)
        return dg + np.diag(k - w * k)

    q = root(residual, q0, jac=jacobian, method="hybr", tol=1e-12).x
    for _ in range(4):  # polish with Newton steps (hybr may stop short of full precision)
        q = q - np.linalg.solve(jacobian(q), residual(q))
    error = float(np.max(np.abs(residual(q))))
    if not error <= 1e-9 * max(1.0, float(np.max(k))):
        raise ValueError(f"no equilibrium found from q0 = {q0}: max residual {error:.1e}")
    return q, theta_of(q)
