"""An n-link robot with elastic joints: the link and motor equations (2)-(3) of Exercise 3.

The link dynamics come from the shared core (DH table -> moving frames -> ``RobotModel``), and the
joints add a diagonal stiffness K and the diagonal motor inertia B_m:

    M(q) qdd + c(q, qd) + g(q) + K (q - theta) = 0        (2)  link equations (g = 0 in the exam)
    B_m thetadd + K (theta - q) = u                       (3)  motor equations

with c(q, qd) = S(q, qd) qd, S from the Christoffel symbols. The state is x = (q, theta, qd, theta_dot).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from helpers.robots.checks import count
from helpers.robots.dh import dh_table, joint_symbols
from helpers.robots.lagrange import RobotModel, potential_energy_dh
from helpers.robots.moving_frames import LinkInertia, kinetic_energy, moving_frames, velocity_symbols


@dataclass
class ElasticJointRobot:
    """Link dynamics ``links`` (M, c, S, g of the rigid links) plus the joint stiffness K and motor inertia B_m.

    ``theta`` are the motor positions, ``theta_dot`` their velocities, ``U`` the links' potential
    energy (g = dU/dq; zero in the exam). ``params`` lists every free symbol (link parameters, then
    the entries of K and B_m), the order numeric code uses.
    """

    links: RobotModel
    K: sp.Matrix
    B_m: sp.Matrix
    theta: tuple[sp.Symbol, ...]
    theta_dot: tuple[sp.Symbol, ...]
    U: sp.Expr = sp.Integer(0)

    def __post_init__(self):
        n = self.links.n
        for name, A in (("K", self.K), ("B_m", self.B_m)):
            if A.shape != (n, n) or not A.is_diagonal():
                raise ValueError(f"{name} must be a diagonal {n}x{n} matrix, got shape {A.shape}")
        if len(self.theta) != n or len(self.theta_dot) != n:
            raise ValueError(f"{n} links but {len(self.theta)} motor positions, {len(self.theta_dot)} velocities")

    @property
    def n(self) -> int:
        return self.links.n

    @property
    def q(self):
        return self.links.q

    @property
    def qd(self):
        return self.links.qd

    @property
    def state(self) -> tuple[sp.Symbol, ...]:
        """x = (q, theta, qd, theta_dot)."""
        return (*self.q, *self.theta, *self.qd, *self.theta_dot)

    @property
    def stiffness_params(self) -> tuple[sp.Symbol, ...]:
        return tuple(self.K.diagonal()) + tuple(self.B_m.diagonal())

    @property
    def params(self) -> tuple[sp.Symbol, ...]:
        return tuple(self.links.params) + self.stiffness_params

    def deflection(self) -> sp.Matrix:
        """delta = q - theta, the elastic deformation of the joints."""
        return sp.Matrix(self.q) - sp.Matrix(self.theta)

    def link_equation(self, qdd) -> sp.Matrix:
        """Left side of (2): M(q) qdd + S(q, qd) qd + g(q) + K (q - theta)."""
        L = self.links
        return L.M * sp.Matrix(qdd) + L.S * sp.Matrix(self.qd) + L.g + self.K * self.deflection()

    def motor_equation(self, thetadd, u) -> sp.Matrix:
        """Left minus right side of (3): B_m thetadd + K (theta - q) - u."""
        return self.B_m * sp.Matrix(thetadd) - self.K * self.deflection() - sp.Matrix(u)

    def link_accelerations(self) -> sp.Matrix:
        """qdd from (2): M(q)^{-1} (-S qd - g - K (q - theta)), with M^{-1} = adj(M) / det(M)."""
        L = self.links
        rhs = -(L.S * sp.Matrix(self.qd) + L.g + self.K * self.deflection())
        return L.M.adjugate() * rhs / L.M.det()

    def motor_accelerations(self, u) -> sp.Matrix:
        """thetadd from (3): B_m^{-1} (u - K (theta - q))."""
        return sp.diag(*[1 / b for b in self.B_m.diagonal()]) * (sp.Matrix(u) + self.K * self.deflection())

    def vector_field(self, u) -> sp.Matrix:
        """xdot = f(x, u) = (qd, theta_dot, qdd, thetadd) of (2)-(3) under the torque u (an n-vector)."""
        return sp.Matrix([*self.qd, *self.theta_dot, *self.link_accelerations(), *self.motor_accelerations(u)])


def diagonal_symbols(name: str, n: int, **assumptions) -> sp.Matrix:
    """diag(name1, ..., namen) with positive symbols: a diagonal, positive definite matrix."""
    n = count(n, "n")
    return sp.diag(*sp.symbols(f"{name}1:{n + 1}", positive=True, **assumptions))


def planar_links(n: int, gravity: bool = False) -> tuple[RobotModel, sp.Expr]:
    """The rigid links of a planar nR arm from its DH table, with symbolic masses, lengths and inertias.

    Link i has length l_i, mass m_i, its CoM at distance d_i from joint i on the link axis and
    inertia I_i about the z axis through the CoM. With ``gravity`` the arm moves in a vertical plane,
    gravity g0 along -y_0, and U(q) comes from ``potential_energy_dh``. Returns the model and U.
    The parameters are ordered l_1..l_n, d_1..d_n, m_1..m_n, I_1..I_n (then g0).
    """
    if int(n) != n or n < 1:
        raise ValueError(f"a planar arm needs n >= 1 links, got n = {n}")
    n = int(n)
    names = [f"{name}{i}" for name in ("l", "d", "m", "I") for i in range(1, n + 1)]
    params = list(sp.symbols(names, positive=True))
    l, d, m, I = (params[k * n:(k + 1) * n] for k in range(4))
    q = joint_symbols(n)
    table = dh_table([(0, l_i, 0, None) for l_i in l], "R" * n, q)
    links = [LinkInertia(m[i], sp.Matrix([d[i] - l[i], 0, 0]), sp.diag(0, 0, I[i])) for i in range(n)]
    qd = velocity_symbols(q)
    U = 0
    if gravity:
        g0 = sp.Symbol("g0", positive=True)
        U = potential_energy_dh(table, links, sp.Matrix([0, -g0, 0]))
        params.append(g0)
    T = kinetic_energy(moving_frames(table, links, qd))
    model = RobotModel.from_energies(T, U, q, qd, params)
    return model, U


def planar_2r_links(gravity: bool = False) -> tuple[RobotModel, sp.Expr]:
    """The rigid links of the planar 2R arm of the notebook: ``planar_links(2, gravity)``."""
    return planar_links(2, gravity)


def elastic_robot(links: RobotModel, U: sp.Expr = sp.Integer(0)) -> ElasticJointRobot:
    """Add elastic joints to rigid links: K = diag(k_i) > 0, B_m = diag(B_mi) > 0, motor states theta, theta_dot."""
    n = links.n
    return ElasticJointRobot(
        links,
        K=diagonal_symbols("k", n),
        B_m=diagonal_symbols("B_m", n),
        theta=joint_symbols(n, "theta"),
        theta_dot=joint_symbols(n, "thetadot"),
        U=sp.sympify(U),
    )


def planar_elastic(n: int, gravity: bool = False) -> ElasticJointRobot:
    """A planar nR arm (``planar_links``) with elastic joints."""
    return elastic_robot(*planar_links(n, gravity))


def planar_2r_elastic(gravity: bool = False) -> ElasticJointRobot:
    """The concrete n = 2 elastic robot of the notebook: planar 2R links with elastic joints."""
    return elastic_robot(*planar_2r_links(gravity))
