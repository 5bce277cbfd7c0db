"""The recursive moving-frames algorithm for the kinetic energy of a serial robot.

For link i, with ^{i-1}R_i and ^{i}r_{i-1,i} from the DH table (standard DH), sigma_i = 1 for a
prismatic joint and 0 for a revolute one, and z = (0, 0, 1), everything in the moving frame i:

    ^iw_i    = ^{i-1}R_i^T (^{i-1}w_{i-1} + (1 - sigma_i) qd_i z)
    ^iv_i    = ^{i-1}R_i^T (^{i-1}v_{i-1} + sigma_i qd_i z) + ^iw_i x ^ir_{i-1,i}
    ^iv_ci   = ^iv_i + ^iw_i x ^ir_ci
    T_i      = 1/2 m_i ^iv_ci^T ^iv_ci + 1/2 ^iw_i^T ^iI_ci ^iw_i

initialised with ^0w_0 = 0, ^0v_0 = 0 (a fixed base). Note that ^iw_i (which already contains qd_i)
is the angular velocity used in the cross product: with ^{i-1}w_{i-1} there one gets the modified
(Craig) DH recursion, which is wrong for a standard DH table.

Then T = sum_i T_i = 1/2 qd^T M(q) qd, and M(q) is the Hessian of T with respect to qd.

The recursion runs on exact polynomials (``dh_ring``: the Jacobians J_wi, J_vi, J_ci of these
velocities in a sparse polynomial ring), and its results are converted to the very expressions
that expanding the recursion above gives (``_moving_frames_expr``, kept as the fallback for data
that are not polynomial with rational coefficients, e.g. Floats).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from helpers.robots.checks import expr_vector, inertia_tensor, nonnegative_expr
from helpers.robots.dh import DHTable, r_prev_in_moving, rotation
from helpers.robots.dh_ring import NotPolynomial, build_ring, inertia_polys, link_jacobians

Z = sp.Matrix([0, 0, 1])


@dataclass(frozen=True)
class LinkInertia:
    """Inertial data of link i, in its own DH frame i.

    ``m``: mass; ``r_c``: ^ir_ci, the CoM position from the origin O_i; ``I_c``: ^iI_ci, the 3x3
    inertia tensor about the CoM. Checked where numbers or assumptions decide (``helpers.robots.checks``),
    each rule for its reason:

    - m >= 0: a negative mass has no meaning, but m = 0 is a real link in published data (the
      Robotics Toolbox's Puma 560, link 1: m = 0, I = diag(0, 0.35, 0)); its r_c then has no effect,
      since it enters only through m (m |v_c|^2, m g^T r_c);
    - r_c finite;
    - I_c symmetric (an inertia tensor is), diagonal >= 0 (a moment of inertia is a sum of m r^2),
      positive semidefinite when numeric (a point mass and a thin rod are semidefinite, not definite).
    """

    m: sp.Expr
    r_c: sp.Matrix
    I_c: sp.Matrix

    def __post_init__(self):
        nonnegative_expr(self.m, "m")
        expr_vector(self.r_c, 3, "r_c")
        inertia_tensor(self.I_c, "I_c")


@dataclass(frozen=True)
class LinkStep:
    """What step i of the recursion yields, all in frame i."""

    omega: sp.Matrix  # ^iw_i
    v: sp.Matrix  # ^iv_i (origin O_i)
    v_c: sp.Matrix  # ^iv_ci (centre of mass)
    T: sp.Expr  # kinetic energy of link i
    jacobians: object = field(default=None, compare=False, repr=False)  # (DHRing, dh_ring.LinkJacobians) or None


def velocity_symbols(q: tuple[sp.Symbol, ...]) -> tuple[sp.Symbol, ...]:
    """qd_i, the joint velocities, named after q (q1 -> qd1)."""
    return tuple(sp.Symbol(f"{qi.name.replace('q', 'qd', 1)}", real=True) for qi in q)


def moving_frames(table: DHTable, links: list[LinkInertia], qd: tuple[sp.Symbol, ...]) -> list[LinkStep]:
    """Run the recursion link by link and return ^iw_i, ^iv_i, ^iv_ci and T_i for every link."""
    if len(links) != table.n:
        raise ValueError(f"{table.n} joints but inertial data for {len(links)} links")
    if len(qd) != table.n:
        raise ValueError(f"{table.n} joints but {len(qd)} joint velocities")
    try:
        return _moving_frames_ring(table, links, tuple(qd))
    except NotPolynomial:
        return _moving_frames_expr(table, links, qd)


def _moving_frames_ring(table: DHTable, links: list[LinkInertia], qd: tuple[sp.Symbol, ...]) -> list[LinkStep]:
    """The recursion on the polynomial Jacobians: v = J qd, T_i = 1/2 (m_i |v_ci|^2 + w_i^T I_ci w_i)."""
    R = build_ring(table, links, qd)
    qd_polys = [R.gen_polys[R.index[x]] for x in qd]
    zero, half = R.ring.zero, sp.QQ(1, 2)

    def times_qd(J):
        out = []
        for row in J:
            v = zero
            for Jij, qdj in zip(row, qd_polys):
                if Jij:
                    v = v + Jij * qdj
            out.append(v)
        return out

    steps = []
    for J, link in zip(link_jacobians(R, table, links), links):
        omega, v, v_c = times_qd(J.J_w), times_qd(J.J_v), times_qd(J.J_c)
        I = [[R.poly(x) for x in row] for row in sp.Matrix(link.I_c).tolist()]
        Iw = [sum((I[a][b] * omega[b] for b in range(3) if I[a][b] and omega[b]), zero) for a in range(3)]
        T = (R.poly(link.m) * sum((x * x for x in v_c if x), zero) + sum((x * y for x, y in zip(omega, Iw) if x and y), zero)) * half
        vec = lambda xs: sp.Matrix([R.expr(x) for x in xs])  # noqa: E731
        steps.append(LinkStep(vec(omega), vec(v), vec(v_c), R.expr(T), jacobians=(R, J)))
    return steps


def _moving_frames_expr(table: DHTable, links: list[LinkInertia], qd: tuple[sp.Symbol, ...]) -> list[LinkStep]:
    """The recursion of the module docstring on sympy expressions, expanded at every step."""
    omega, v = sp.zeros(3, 1), sp.zeros(3, 1)
    steps = []
    for row, link, qdi in zip(table.rows, links, qd):
        sigma = 1 if row.joint == "P" else 0
        Rt = rotation(row).T
        omega = Rt * (omega + (1 - sigma) * qdi * Z)
        v = Rt * (v + sigma * qdi * Z) + omega.cross(r_prev_in_moving(row))
        omega, v = _expand(omega), _expand(v)
        v_c = _expand(v + omega.cross(sp.Matrix(link.r_c)))
        T = sp.Rational(1, 2) * link.m * (v_c.T * v_c)[0] + sp.Rational(1, 2) * (omega.T * sp.Matrix(link.I_c) * omega)[0]
        steps.append(LinkStep(omega, v, v_c, sp.expand(T)))
    return steps


def kinetic_energy(steps: list[LinkStep]) -> sp.Expr:
    """T = sum of the link kinetic energies T_i."""
    return sp.Add(*(step.T for step in steps))


def inertia_from_kinetic_energy(T: sp.Expr, qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """M(q) = d^2 T / d qd^2, the Hessian of the kinetic energy with respect to the joint velocities."""
    return sp.hessian(T, qd)


def _expand(vector: sp.Matrix) -> sp.Matrix:
    return vector.applyfunc(sp.expand)


def inertia_from_steps(steps: list[LinkStep], links: list[LinkInertia], qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """M(q) = sum_i (m_i J_ci^T J_ci + J_wi^T ^iI_ci J_wi), where ^iv_ci = J_ci qd and ^iw_i = J_wi qd.

    The same matrix as ``inertia_from_kinetic_energy`` (the Hessian of T = sum_i T_i in qd), computed
    link by link in closed form: T_i = 1/2 qd^T (m_i J_ci^T J_ci + J_wi^T I_ci J_wi) qd, since the
    velocities of the moving-frames recursion are linear in qd. Steps from ``moving_frames`` carry
    their polynomial Jacobians, so M is formed on the polynomials (a 6R arm in well under a second,
    where differentiating the expanded T twice takes 10-20 s); other steps are differentiated as
    expressions.
    """
    if len(steps) != len(links):
        raise ValueError(f"{len(steps)} recursion steps but inertial data for {len(links)} links")
    if steps and all(step.jacobians is not None for step in steps):
        R = steps[0].jacobians[0]
        if tuple(qd) == R.qd and all(step.jacobians[0] is R for step in steps):
            try:
                return R.symmetric_matrix(inertia_polys(R, [step.jacobians[1] for step in steps], links), len(qd))
            except NotPolynomial:
                pass
    n = len(qd)
    M = sp.zeros(n, n)
    for step, link in zip(steps, links):
        J_c, J_w = step.v_c.jacobian(qd), step.omega.jacobian(qd)
        M += link.m * (J_c.T * J_c) + J_w.T * sp.Matrix(link.I_c) * J_w
    return M.applyfunc(sp.expand)


def inertia_matrix(table: DHTable, links: list[LinkInertia]) -> sp.Matrix:
    """M(q) = sum_i (m_i J_ci^T J_ci + J_wi^T ^iI_ci J_wi), straight from the DH table, every entry expanded.

    The same matrix as ``inertia_from_steps(moving_frames(table, links, qd), links, qd)``, without
    forming the link velocities and energies as expressions: for a 6R arm with generic links this
    takes a fraction of a second.
    """
    if len(links) != table.n:
        raise ValueError(f"{table.n} joints but inertial data for {len(links)} links")
    try:
        R = build_ring(table, links)
        return R.symmetric_matrix(inertia_polys(R, link_jacobians(R, table, links), links), table.n)
    except NotPolynomial:
        qd = velocity_symbols(table.q)
        return inertia_from_steps(_moving_frames_expr(table, links, qd), links, qd)

