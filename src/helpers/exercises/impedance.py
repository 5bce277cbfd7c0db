"""Family ex8: Cartesian impedance control of a planar 2R arm in contact with an elastic wall.

A draw is a 2R arm (``robots.two_link``: lengths, masses, CoM distances, inertias) in a vertical plane
(gravity along -y0) or a horizontal one, an elastic wall of stiffness k_e filling a half-plane
x0 >= x_e, x0 <= x_e, y0 >= y_e or y0 <= y_e, and an impedance controller with diagonal M_d, D_d, K_d
(frame 0) and a constant reference p_d inside the wall. The laws and formulas are those of
``control.impedance`` (eqs. (1)-(7) there; F is the force the wall exerts on the end effector, and
e = p - p_d).

Asked, at an instant of contact (q, qd and the measured F given): the Cartesian inertia Lambda(q), the
torque of the law with force measurement (2) and of the law without it (4); then the damping ratio of
the contact loop along the normal with the given d_n, the critical d_n, and the rest position and
contact force.

Verified, independently of the library's laws and of its lambdified model:

- the printed dynamic coefficients a_1 ... a_5 against Pinocchio (CRBA, RNEA) at random states;
- Lambda against (J M^{-1} J^T)^{-1} with Pinocchio's M and J by central differences of the numpy
  geometry (``ui.drawing.planar_joint_positions``);
- each torque by its closed loop at the instant: Pinocchio's ABA gives qdd under tau + J^T F, the
  geometry's second difference gives Jdot qd, and M_d edd + D_d ed + K_d e = F (Lambda(q) for the
  law without force) holds;
- a ``solve_ivp`` run of the 2R under law (2) with the critical d_n against the spring wall (the
  library's full dynamics, not the reduced model), from rest on the wall's surface: the rest
  position and force equal (6) to 1e-6, the normal coordinate never overshoots, and the exponent
  fitted from the run (``fitted_double_root``) is the double root -w_n.

Rejected: a configuration near the singularity (|sin q2| < ``MIN_SIN_Q2``) at any of the three
configurations used, or a contact point out of the comfortable workspace, or a wall so stiff that
the rest position x_ss and the surface read alike to 3 significant digits (then "the end effector
rests on the surface" would be marked right, and the elastic wall that the exercise is about would
not show in its answer).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from helpers.control import impedance as imp
from helpers.control.impedance_sim import Gains, fitted_double_root, simulate_contact
from helpers.grading.check import reads_as_right
from helpers.exercises.variant import Variant, worded
from helpers.statements import impedance as words
from helpers.statements.impedance import AXIS_NAMES, wall_text
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.robots import two_link
from helpers.robots.pinocchio_model import crba_M
from helpers.ui.drawing import planar_joint_positions

KEY = "ex8"
TITLE = "Cartesian impedance control in contact with a wall"
MIN_SIN_Q2 = 0.3              # |sin q2| below this: too close to the singularity
SETTLE = 20.0                 # the run lasts 20 time constants 1/w of the slower axis
STEADY_BOUND = 1e-6           # |x(t_f) - x_ss| [m], |F(t_f) - F_ss| / |F_ss|
FIT_BOUND = 1e-4              # |lambda - w_n| / w_n and |B/A - lambda| / lambda
INSTANT_BOUND = 1e-5          # closed loop at the instant, relative to |F| + |K_d e| + 1
MODEL_BOUND = 1e-9            # printed coefficients vs Pinocchio, relative
OVERSHOOT_BOUND = 1e-9        # [m] beyond x_ss along the normal
FD_STEP = 1e-4


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad)."""

    lengths: tuple[float, float]
    masses: tuple[float, float]
    com: tuple[float, float]              # d_i: CoM of link i on x_i at d_i from joint i
    inertia: tuple[float, float]          # I_i about the CoM, normal to the plane
    g0: float                             # 9.81 (vertical plane, gravity along -y0) or 0 (horizontal)
    elbow: int                            # +1 (q2 > 0) or -1
    axis: int                             # the wall's normal: 0 (x0) or 1 (y0)
    side: int                             # the wall is where side (p_axis - x_e) > 0
    x_e: float
    k_e: float
    m_d: tuple[float, float]              # M_d = diag(m_d), frame 0
    d_d: tuple[float, float]
    k_d: tuple[float, float]
    p_d: tuple[float, float]
    p0: tuple[float, float]               # start at rest, on the wall's surface, below p_d (the run)
    q: tuple[float, float]                # the instant asked
    qd: tuple[float, float]
    F: tuple[float, float]                # the force measured at that instant

    @property
    def wall(self) -> imp.Wall:
        return imp.Wall(self.axis, self.side, self.x_e, self.k_e)

    @property
    def values(self) -> dict:
        return two_link.parameter_values(self.masses, self.com, self.inertia, self.lengths, self.g0)

    @property
    def q0(self) -> np.ndarray:
        return two_link.inverse_kinematics(self.p0, self.lengths, self.elbow)

    @property
    def normal(self) -> tuple[float, float, float]:
        """(m_n, d_n, k_n): the gains along the wall's normal."""
        n = self.axis
        return self.m_d[n], self.d_d[n], self.k_d[n]


def _r(x, digits=2) -> float:
    return float(round(float(x), digits))


def draw(rng: np.random.Generator) -> Params:
    lengths = (_r(rng.uniform(0.5, 1.0)), _r(rng.uniform(0.4, 0.9)))
    masses = (_r(rng.uniform(2.0, 8.0), 1), _r(rng.uniform(1.0, 5.0), 1))
    com = tuple(_r(rng.uniform(0.35, 0.65) * l) for l in lengths)
    inertia = tuple(_r(m * l * l / 12, 3) for m, l in zip(masses, lengths))
    g0 = 9.81 if rng.random() < 0.6 else 0.0
    elbow = int(rng.choice([1, -1]))
    axis, side = int(rng.integers(0, 2)), int(rng.choice([1, -1]))
    reach = lengths[0] + lengths[1]
    # the contact point: on the side of the base where the wall is, at 30-95 % of the reach (the edges rejected)
    r = rng.uniform(0.3 * reach, 0.95 * reach)
    lo, hi = (-0.25 * math.pi, 0.25 * math.pi)
    phi = rng.uniform(lo, hi) + {(0, 1): 0.0, (0, -1): math.pi, (1, 1): 0.5 * math.pi, (1, -1): -0.5 * math.pi}[(axis, side)]
    contact = np.array([r * math.cos(phi), r * math.sin(phi)])
    x_e = _r(contact[axis])
    t = 1 - axis
    depth = _r(rng.uniform(0.02, 0.08), 3)
    p_d = np.zeros(2)
    p_d[axis], p_d[t] = x_e + side * depth, _r(contact[t])
    p0 = p_d.copy()
    p0[axis] = x_e
    m_d = tuple(float(rng.integers(1, 11)) for _ in range(2))
    k_d = tuple(float(50 * rng.integers(4, 41)) for _ in range(2))
    k_e = float(500 * rng.integers(2, 41))
    d_d = [0.0, 0.0]
    zeta_n = rng.uniform(0.3, 1.6)
    d_d[axis] = _r(zeta_n * imp.critical_damping(m_d[axis], k_d[axis], k_e), 1)
    d_d[t] = _r(2 * math.sqrt(m_d[t] * k_d[t]), 1)  # about critical in free motion along the tangent
    # the instant asked: inside the wall, between the surface and p_d, moving
    p_s = p_d.copy()
    p_s[axis] = x_e + side * _r(rng.uniform(0.2, 0.8) * depth, 3)
    p_s[t] = _r(p_d[t] + rng.uniform(-0.05, 0.05))
    try:
        q = tuple(_r(x, 3) for x in two_link.inverse_kinematics(p_s, lengths, elbow))
    except ValueError:
        q = (0.0, 0.0)  # rejected below
    qd = tuple(_r(rng.uniform(-1.0, 1.0)) for _ in range(2))
    F = imp.Wall(axis, side, x_e, k_e).force(two_link.position(q, lengths))
    return Params(lengths, masses, com, inertia, g0, elbow, axis, side, x_e, k_e, m_d, tuple(d_d), k_d,
                  tuple(float(x) for x in p_d), tuple(float(x) for x in p0), q, qd, tuple(_r(x, 1) for x in F))


def reject(params: Params) -> str | None:
    reach = params.lengths[0] + params.lengths[1]
    wall = params.wall
    x_ss, _ = imp.steady_state(params.p_d, np.diag(params.k_d), wall)
    points = {"the start p0": params.p0, "the reference p_d": params.p_d, "the rest position": x_ss}
    for name, p in points.items():
        radius = float(np.hypot(*p))
        if not abs(params.lengths[0] - params.lengths[1]) + 0.1 <= radius <= 0.95 * reach:
            return f"{name} at |p| = {radius:.3f} m is outside the comfortable workspace"
    if wall.penetration(np.zeros(2)) > -0.15:
        return "the base is inside the wall or within 0.15 m of it"
    configurations = {"q (the instant asked)": np.array(params.q)}
    for name, p in (("q0 (the start)", params.p0), ("the rest configuration", x_ss)):
        configurations[name] = two_link.inverse_kinematics(p, params.lengths, params.elbow)
    for name, q in configurations.items():
        if abs(math.sin(q[1])) < MIN_SIN_Q2:
            return f"{name} has |sin q2| = {abs(math.sin(q[1])):.2f} < {MIN_SIN_Q2}: too close to the singularity"
    if wall.penetration(two_link.position(params.q, params.lengths)) <= 1e-3:
        return "the instant asked is not in contact (penetration below 1 mm)"
    surface = np.array(params.p_d)
    surface[params.axis] = params.x_e
    if reads_as_right(vector_answer("x_ss", "", x_ss, "m"), surface):
        return (f"the wall is too stiff to show: the rest position sinks {wall.penetration(x_ss) * 1e3:.2f} mm into it, "
                "and the surface typed to 3 significant digits reads as x_ss")
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    coefficients: tuple[float, ...]       # a1 ... a5 of the printed model
    state: imp.RobotState
    Lambda: np.ndarray
    tau_force: np.ndarray
    tau_no_force: np.ndarray
    zeta: float
    d_crit: float
    omega: float
    x_ss: np.ndarray
    F_ss: np.ndarray
    mistakes: dict


def solve(params: Params) -> Solution:
    mo, values, L = two_link.model(), params.values, params.lengths
    q, qd = np.array(params.q), np.array(params.qd)
    J = two_link.jacobian(q, L)
    p = two_link.position(q, L)
    state = imp.RobotState(mo.M_num(q, values), mo.c_num(q, qd, values), mo.g_num(q, values), J,
                           two_link.jacobian_dot_qd(q, qd, L), p - np.array(params.p_d), J @ qd)
    M_d, D_d, K_d = np.diag(params.m_d), np.diag(params.d_d), np.diag(params.k_d)
    F = np.array(params.F)
    m_n, d_n, k_n = params.normal
    x_ss, F_ss = imp.steady_state(params.p_d, K_d, params.wall)
    n, side, depth = params.axis, params.side, params.side * (params.p_d[params.axis] - params.x_e)
    # the typical mistakes, each the library's formula with one thing wrong
    Lambda = imp.cartesian_inertia(state.M, J)
    wrong_e = imp.RobotState(state.M, state.c, state.g, J, state.Jdot_qd, -state.e, -state.ed)
    no_gravity = imp.RobotState(state.M, state.c, np.zeros(2), J, state.Jdot_qd, state.e, state.ed)
    # J^T in place of J^{-1}: M J^T (-Jdot qd + M_d^{-1}(F - D_d ed - K_d e)) + c + g - J^T F
    a = -state.Jdot_qd + np.linalg.solve(M_d, F - D_d @ state.ed - K_d @ state.e)
    mistakes = {
        "Lambda": (("inverse_missing", "this is J M⁻¹ Jᵀ, the inverse of the Cartesian inertia: Λ = (J M⁻¹ Jᵀ)⁻¹",
                    J @ np.linalg.solve(state.M, J.T)),
                   ("joint_inertia", "this is M(q), the joint-space inertia: the Cartesian one is Λ = J⁻ᵀ M J⁻¹", state.M)),
        "tau_force": (("transpose", "Jᵀ is used in place of J⁻¹ in the acceleration term M J⁻¹(…)",
                       state.M @ J.T @ a + state.c + state.g - J.T @ F),
                      ("no_JtF", "the term −Jᵀ F is missing: the law must cancel the measured force that enters "
                       "the model as + Jᵀ F", imp.tau_force(state.M, state.c, state.g, J, state.Jdot_qd, state.e,
                                                            state.ed, state.pdd_d, F, M_d, D_d, K_d) + J.T @ F),
                      ("F_sign", "the sign of F is flipped: F is the force the wall exerts on the end effector",
                       imp.torque_with_force(state, -F, M_d, D_d, K_d))),
        "tau_no_force": (("simple", "this is g − Jᵀ(K_d e + D_d ė): the terms c − M J⁻¹ J̇ q̇ are missing "
                          "(they vanish only at rest)", imp.simple_torque(state, D_d, K_d)),
                         ("no_gravity", "the gravity term g(q) is missing", imp.torque_without_force(no_gravity, D_d, K_d)),
                         ("e_sign", "the sign of e is flipped: e = p − p_d, so the spring pulls with −Jᵀ K_d e",
                          imp.torque_without_force(wrong_e, D_d, K_d))),
        "zeta": (("free_stiffness", "this is the damping ratio of the free motion: in contact the stiffness is k_d + k_e",
                  d_n / (2 * math.sqrt(m_n * k_n))),
                 ("no_mass", "the apparent mass m_d is missing: ζ = d_d / (2√(m_d (k_d + k_e)))",
                  d_n / (2 * math.sqrt(k_n + params.k_e)))),
        "d_crit": (("free_stiffness", "this is critical damping in free motion, 2√(m_d k_d): in contact the "
                    "stiffness is k_d + k_e", 2 * math.sqrt(m_n * k_n)),
                   ("no_mass", "the apparent mass m_d is missing: d_d = 2√(m_d (k_d + k_e))", 2 * math.sqrt(k_n + params.k_e)),
                   ("env_only", "only the wall's stiffness is used: in contact both springs act, k_d + k_e",
                    2 * math.sqrt(m_n * params.k_e))),
        "x_ss": (("reference", "this is p_d: the wall stops the end effector before the reference", np.array(params.p_d)),
                 ("surface", "this is the wall's surface: the wall is elastic, the end effector sinks into it",
                  np.where(np.arange(2) == n, params.x_e, np.array(params.p_d))),
                 ("swapped", "k_d and k_e are swapped: x_ss = (k_d x_d + k_e x_e)/(k_d + k_e)",
                  np.where(np.arange(2) == n, (params.k_e * params.p_d[n] + k_n * params.x_e) / (k_n + params.k_e),
                           np.array(params.p_d)))),
        "F_ss": (("K_d_alone", "this is k_d (x_d − x_e), the controller's spring alone: the two springs act in "
                  "series, k_d k_e/(k_d + k_e)", -side * k_n * depth * np.eye(2)[n] + 0.0),
                 ("k_e_alone", "this is k_e (x_d − x_e), as if the end effector reached p_d: the two springs act in "
                  "series, k_d k_e/(k_d + k_e)", -side * params.k_e * depth * np.eye(2)[n] + 0.0),
                 ("sign", "this is the force the end effector exerts on the wall: the one asked is the wall's on "
                  "the end effector", 0.0 - F_ss)),
    }
    return Solution(two_link.dynamic_coefficients(params.values), state, Lambda, imp.torque_with_force(state, F, M_d, D_d, K_d),
                    imp.torque_without_force(state, D_d, K_d), imp.damping_ratio(m_n, d_n, k_n, params.k_e),
                    imp.critical_damping(m_n, k_n, params.k_e), imp.natural_frequency(m_n, k_n, params.k_e),
                    x_ss, F_ss, mistakes)


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
def _geometry(q, lengths) -> np.ndarray:
    return planar_joint_positions(q, lengths)[-1]


def _fd_jacobian(q, lengths, h=1e-6) -> np.ndarray:
    return np.column_stack([(_geometry(q + h * e, lengths) - _geometry(q - h * e, lengths)) / (2 * h) for e in np.eye(2)])


def _fd_Jdot_qd(q, qd, lengths, h=FD_STEP) -> np.ndarray:
    """d^2/ds^2 p(q + s qd) at s = 0 = qd^T (d^2 p/dq^2) qd = Jdot qd, by a central second difference."""
    return (_geometry(q + h * qd, lengths) - 2 * _geometry(q, lengths) + _geometry(q - h * qd, lengths)) / (h * h)


def verify(params: Params, sol: Solution) -> list[Check]:
    checks = []
    model = two_link.pinocchio_model(params.masses, params.com, params.inertia, params.lengths, params.g0)
    data = model.createData()
    worst = two_link.coefficient_model_error(model, sol.coefficients, np.random.default_rng(8))
    checks.append(Check("printed model vs Pinocchio", bool(worst <= MODEL_BOUND),
                        f"M, c + g and g of the coefficients a1..a5 against CRBA, RNEA and the generalized gravity "
                        f"at 5 random states: max relative difference {worst:.1e} (bound {MODEL_BOUND:g})", float(worst), MODEL_BOUND))

    q, qd, L = np.array(params.q), np.array(params.qd), params.lengths
    M_pin = crba_M(model, q, data)
    J = _fd_jacobian(q, L)
    Lambda = np.linalg.inv(J @ np.linalg.solve(M_pin, J.T))
    err = float(np.abs(Lambda - sol.Lambda).max() / np.abs(Lambda).max())
    checks.append(Check("Lambda vs Pinocchio and finite differences", bool(err <= 1e-7),
                        f"(J M⁻¹ Jᵀ)⁻¹ with Pinocchio's M and J by central differences of the geometry: "
                        f"max relative difference {err:.1e} (bound 1e-7)", err, 1e-7))

    F = np.array(params.F)
    e = _geometry(q, L) - np.array(params.p_d)
    ed = J @ qd
    Jdot_qd = _fd_Jdot_qd(q, qd, L)
    M_d, D_d, K_d = np.diag(params.m_d), np.diag(params.d_d), np.diag(params.k_d)
    for name, tau, inertia, law in (("with force measurement", sol.tau_force, M_d, "M_d"),
                                    ("without force measurement", sol.tau_no_force, Lambda, "Λ(q)")):
        qdd = np.array(pin.aba(model, data, q, qd, tau + J.T @ F))
        edd = J @ qdd + Jdot_qd
        residual = inertia @ edd + D_d @ ed + K_d @ e - F
        scale = 1.0 + np.abs(F).max() + np.abs(K_d @ e).max()
        err = float(np.abs(residual).max() / scale)
        checks.append(Check(f"closed loop {name}", bool(err <= INSTANT_BOUND),
                            f"Pinocchio's ABA under tau + Jᵀ F, J̇ q̇ by a second difference of the geometry: "
                            f"max |{law} ë + D_d ė + K_d e − F| / (1 + |F| + |K_d e|) = {err:.1e} (bound {INSTANT_BOUND:g})",
                            err, INSTANT_BOUND))

    checks.extend(_verify_run(params, sol))
    return checks


def critical_gains(params: Params, sol: Solution) -> Gains:
    """The controller of the run: the statement's gains with d_n = the critical one (the answer)."""
    d = list(params.d_d)
    d[params.axis] = sol.d_crit
    return Gains(np.diag(params.m_d), np.diag(d), np.diag(params.k_d), np.array(params.p_d))


def run_time(params: Params, sol: Solution) -> float:
    """20 time constants 1/w_n of the contact loop (the start is on the reference's tangent coordinate)."""
    return SETTLE / sol.omega


def simulate(params: Params, sol: Solution, samples: int = 401):
    return simulate_contact(params.lengths, params.values, critical_gains(params, sol), params.wall, params.q0,
                            run_time(params, sol), samples=samples)


def _verify_run(params: Params, sol: Solution) -> list[Check]:
    run = simulate(params, sol)
    n = params.axis
    position_err = float(np.abs(run.p[-1] - sol.x_ss).max())
    force_err = float(np.abs(run.F[-1] - sol.F_ss).max() / max(np.abs(sol.F_ss).max(), 1e-12))
    steady = max(position_err, force_err)
    checks = [Check("simulated rest position and force", bool(steady <= STEADY_BOUND),
                    f"2R under the law with force measurement, d_n = {sol.d_crit:.4f} N s/m, against the spring wall "
                    f"({run.t.size} samples over {run.t[-1]:.3f} s): |x(t_f) − x_ss| = {position_err:.1e} m, "
                    f"|F(t_f) − F_ss| / |F_ss| = {force_err:.1e} (bound {STEADY_BOUND:g})", steady, STEADY_BOUND)]
    y = run.p[:, n] - sol.x_ss[n]
    overshoot = float(max(0.0, -(np.sign(y[0]) * y).min()))
    contact = float(min(params.side * (run.p[:, n] - params.x_e)))
    ok = bool(overshoot <= OVERSHOOT_BOUND and contact >= -1e-12)
    checks.append(Check("no overshoot along the normal", ok,
                        f"the normal coordinate goes from the surface to x_ss without passing it: overshoot "
                        f"{overshoot:.1e} m (bound {OVERSHOOT_BOUND:g}), least penetration {contact:.1e} m (in contact)",
                        overshoot, OVERSHOOT_BOUND))
    window = (run.t > 0) & (run.t <= 10.0 / sol.omega)
    lam, A, B = fitted_double_root(run.t[window], y[window])
    err = max(abs(lam - sol.omega) / sol.omega, abs(B / A - lam) / lam)
    checks.append(Check("fitted double root", bool(err <= FIT_BOUND),
                        f"least squares of (A + B t) e^(−λt) on the simulated normal error over 10/ω_n: "
                        f"λ = {lam:.6f} 1/s, ω_n = {sol.omega:.6f} rad/s, B/A = {B / A:.6f}; max relative "
                        f"difference {err:.1e} (bound {FIT_BOUND:g})", err, FIT_BOUND))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.impedance)
# ---------------------------------------------------------------------------------------------------
def _answers(params: Params, sol: Solution):
    mk = sol.mistakes
    answers = [
        with_mistakes(vector_answer("Lambda", r"\boldsymbol\Lambda(\boldsymbol q)", sol.Lambda, "kg", matrix=True,
                                    note="row by row"), *mk["Lambda"]),
        with_mistakes(vector_answer("tau_force", r"\boldsymbol\tau \text{ (with force measurement)}", sol.tau_force,
                                    "N m"), *mk["tau_force"]),
        with_mistakes(vector_answer("tau_no_force", r"\boldsymbol\tau \text{ (without force measurement)}",
                                    sol.tau_no_force, "N m"), *mk["tau_no_force"]),
        with_mistakes(number_answer("zeta", r"\zeta \text{ (in contact, normal direction)}", sol.zeta), *mk["zeta"]),
        with_mistakes(number_answer("d_crit", r"d_{d,n} \text{ (critical in contact)}", sol.d_crit, "N s/m"), *mk["d_crit"]),
        with_mistakes(vector_answer("x_ss", r"\boldsymbol x_{ss}", sol.x_ss, "m"), *mk["x_ss"]),
        with_mistakes(vector_answer("F_ss", r"\boldsymbol F_{ss}", sol.F_ss, "N",
                                    note="the force the wall exerts on the end effector, frame 0"), *mk["F_ss"]),
    ]
    return tuple(answers)


def data(params: Params, sol: Solution) -> dict:
    return {
        "robot": "2R", "plane": "vertical" if params.g0 else "horizontal", "g0": params.g0,
        "gravity": "-y0" if params.g0 else None,
        "link_lengths": list(params.lengths), "masses": list(params.masses), "com_distances": list(params.com),
        "inertias": list(params.inertia), "elbow": params.elbow,
        "dynamic_coefficients": [round(a, 6) for a in sol.coefficients],
        "model": "M = [[a1 + 2 a2 c2, a3 + a2 c2], [a3 + a2 c2, a3]], c = a2 s2 (-(2 qd1 qd2 + qd2^2), qd1^2), "
                 "g = (a4 c1 + a5 c12, a5 c12)",
        "wall": {"normal_axis": AXIS_NAMES[params.axis].replace("_", ""), "side": params.side, "x_e": params.x_e,
                 "k_e": params.k_e, "region": wall_text(params, tex=False),
                 "force": "F_n = -k_e (p_n - x_e) inside the wall, 0 outside; F_t = 0"},
        "controller": {"error": "e = p - p_d", "F": "the force the environment exerts on the end effector",
                       "M_d": list(params.m_d), "D_d": list(params.d_d), "K_d": list(params.k_d),
                       "p_d": list(params.p_d), "pdd_d": [0.0, 0.0], "pd_d": [0.0, 0.0]},
        "instant": {"q": list(params.q), "qd": list(params.qd), "F_measured": list(params.F)},
        "simulation": {"p0": list(params.p0), "qd0": [0.0, 0.0], "d_n": "the critical value (question 5)"},
        "figure_alt": words.figure_alt(params),
    }


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))
