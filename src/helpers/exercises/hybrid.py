"""Family ex14: hybrid force/velocity control of a planar 2R arm whose end effector slides on a straight surface.

A draw is a 2R arm (``robots.two_link``: lengths, masses, CoM distances, inertias) in a vertical plane
(gravity along -y0) or a horizontal one, a frictionless straight surface given either by two of its
points or by one point and the angle of the line (the base on one side of it, never at 0 or 180 deg
from x0, where J and J_t, and R_t and R_t^T, would coincide), a configuration q with the end effector on
the surface, the desired sliding speed v_t and normal force f_n (< 0: the robot pushes), the gains
k_v, k_f, k_d of the hybrid law, the surface's stiffness k_e and a misalignment delta of the
controller's task frame. The mathematics is ``control.hybrid`` (eqs. (1)-(9) there: t along the
surface, n = t turned by +90 deg toward the robot, f the force the robot applies on the surface) and
``control.hybrid_sim``.

Asked (4 significant digits): the task-frame directions t and n in frame 0 (the constraint frame:
natural xd_n = 0, f_t = 0; artificial xd_t = v_t, f_n = f_d), the task-frame Jacobian J_t = R_t^T J,
the joint velocity qd that slides at v_t, the static torque tau that applies f_n (gravity included in a
vertical plane), and under the misaligned frame the steady normal force of eq. (8) (the steady sliding
speed v_t / cos delta is shown in the solution, not asked: for the small delta that keep contact it reads
as v_t at 3 significant digits).

Verified, independently of the formulas asked:

- t and n against the line's geometry (the two points of the statement, or the point and the angle):
  normal and parallel to it, unit, right-handed, the base on the +n side (``check_directions``);
- J_t against central differences of R_t^T (p(q) - o), p from ``ui.drawing.planar_joint_positions``;
- qd and tau recomputed in frame 0 (``check_command``): J qd = v_t t and J^{-T}(tau - g) = f_n n;
- the gravity torque of the printed coefficients a4, a5 against Pinocchio's generalized gravity;
- a ``solve_ivp`` run of the whole arm under the hybrid law against a stiff elastic surface from rest
  on it: the sliding speed and normal force reached are the commanded ones (``check_hybrid``);
- a second run with the controller's frame turned by delta: the reached force and speed are the answers
  of the closed form (8).

Rejected: a configuration near the singularity or an elbow inside the wall at the start, along or at the
end of the simulated path; a path out of reach; a base within 0.2 m of the surface; a surface within 15
deg of x0's direction; a misaligned controller that barely keeps contact (or leaves the surface at the
start); a steady force error too small to show at 3 significant digits.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from helpers.control import hybrid as hy
from helpers.control import hybrid_sim as hs
from helpers.exercises.variant import Variant, worded
from helpers.statements import hybrid as words
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.check import reads_as_right
from helpers.grading.mistakes import with_mistakes
from helpers.robots import two_link
from helpers.robots.catalog import planar_2r
from helpers.robots.pinocchio_model import PinocchioBuilder
from helpers.ui.drawing import planar_joint_positions

KEY = "ex14"
TITLE = "Hybrid force/velocity control on a straight surface"
MIN_SIN_Q2 = 0.3              # |sin q2| below this: too close to the singularity
MIN_LINE_ANGLE = 15.0         # [deg] the line at least this far from x0's direction (J vs J_t, R_t vs R_t^T)
MIN_BASE_DISTANCE = 0.2       # [m] of the base from the surface
CONTACT_MARGIN = 0.3          # the misaligned steady force at least this fraction of f_d
SETTLE = 20.0                 # a run lasts 20 time constants of its slowest mode
SAMPLES = 201
DIRECTION_BOUND = 1e-12
FD_BOUND = 1e-7               # J_t against central differences [m]
COMMAND_BOUND = 1e-10         # relative, base-frame recomputation of qd and tau
GRAVITY_BOUND = 1e-9          # relative, against Pinocchio
RUN_BOUND = 1e-5              # relative, the reached speed and force against the commanded / closed form
CONTACT_BOUND = 1e-9          # [m] the aligned run never leaves the surface (x_n <= this)
FD_STEP = 1e-6


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (the angles of the surface and of delta in degrees)."""

    lengths: tuple[float, float]
    masses: tuple[float, float]
    com: tuple[float, float]              # d_i: CoM of link i on x_i at d_i from joint i
    inertia: tuple[float, float]          # I_i about the CoM, normal to the plane
    g0: float                             # 9.81 (vertical plane, gravity along -y0) or 0 (horizontal)
    elbow: int
    given: str                            # "points" (p_a, p_b) or "angle" (o, beta)
    p_a: tuple[float, float]              # "points": two points of the line; "angle": p_a = o, the point
    p_b: tuple[float, float] | None
    beta_deg: float | None                # "angle": the line's angle from x0 in [0, 180) deg
    q: tuple[float, float]
    v_t: float                            # the desired sliding speed along t [m/s]
    f_n: float                            # the desired normal force, robot on surface (< 0) [N]
    k_e: float                            # the surface's stiffness [N/m]
    k_v: float                            # [1/s]
    k_f: float                            # [m/(s^2 N)]
    k_d: float                            # [1/s]
    delta_deg: float                      # the controller's frame turned by delta from the true one [deg]

    @property
    def surface(self) -> hy.Surface:
        if self.given == "points":
            return hy.surface_from_points(self.p_a, self.p_b)
        return hy.surface_from_points(self.p_a, np.array(self.p_a) + self.line_direction)

    @property
    def line_direction(self) -> np.ndarray:
        """A unit vector along the line as the data give it: p_b - p_a, or (cos beta, sin beta)."""
        if self.given == "points":
            d = np.array(self.p_b) - np.array(self.p_a)
            return d / np.linalg.norm(d)
        b = math.radians(self.beta_deg)
        return np.array([math.cos(b), math.sin(b)])

    @property
    def values(self) -> dict:
        return two_link.parameter_values(self.masses, self.com, self.inertia, self.lengths, self.g0)

    @property
    def gains(self) -> hy.HybridGains:
        return hy.HybridGains(self.k_v, self.k_f, self.k_d)

    @property
    def delta(self) -> float:
        return math.radians(self.delta_deg)

    @property
    def s0(self) -> float:
        """The start of the runs: p(q) projected on the surface, s0 = t.(p(q) - o)."""
        surface = self.surface
        return float(surface.t @ (hy.position(self.q, self.lengths) - surface.o))

    @property
    def q0(self) -> np.ndarray:
        return hs.configuration_on_surface(self.lengths, self.surface, self.s0, self.elbow)


def _r(x, digits=2) -> float:
    return float(round(float(x), digits))


def draw(rng: np.random.Generator) -> Params:
    lengths = (_r(rng.uniform(0.5, 1.0)), _r(rng.uniform(0.4, 0.9)))
    masses = (_r(rng.uniform(2.0, 8.0), 1), _r(rng.uniform(1.0, 5.0), 1))
    com = tuple(_r(rng.uniform(0.35, 0.65) * l) for l in lengths)
    inertia = tuple(_r(m * l * l / 12, 3) for m, l in zip(masses, lengths))
    g0 = 9.81 if rng.random() < 0.6 else 0.0
    elbow = int(rng.choice([1, -1]))
    reach = lengths[0] + lengths[1]
    # the task frame: alpha (t from x0) at least 15 deg from 0 and 180 deg, either sign
    alpha = math.radians(float(rng.integers(15, 166)) * float(rng.choice([1, -1])))
    t, n = np.array([math.cos(alpha), math.sin(alpha)]), np.array([-math.sin(alpha), math.cos(alpha)])
    distance = rng.uniform(0.3, 0.7) * reach
    foot = -distance * n                     # the base's projection on the line: n.(0 - foot) = distance > 0
    given = "points" if rng.random() < 0.5 else "angle"
    if given == "points":
        s_a, s_b = rng.uniform(-0.6, -0.15) * reach, rng.uniform(0.15, 0.6) * reach
        if rng.random() < 0.5:
            s_a, s_b = s_b, s_a
        p_a = tuple(_r(x) for x in foot + s_a * t)
        p_b, beta = tuple(_r(x) for x in foot + s_b * t), None
    else:
        p_a = tuple(_r(x) for x in foot + rng.uniform(-0.4, 0.4) * reach * t)
        p_b, beta = None, float(round(math.degrees(alpha)) % 180)
    params = Params(lengths, masses, com, inertia, g0, elbow, given, p_a, p_b, beta, (0.0, 0.0), 0.0, -1.0,
                    1.0, 1.0, 1.0, 1.0, 0.0)
    surface = params.surface
    # the contact point: at |p| = r on the (rounded) line, either side of the base's foot
    d = surface.normal_coordinate(np.zeros(2))
    r = rng.uniform(max(d + 0.05, abs(lengths[0] - lengths[1]) + 0.15), 0.88 * reach)
    s = float(rng.choice([1, -1])) * math.sqrt(max(r * r - d * d, 0.0))
    foot = -d * surface.n
    q = (0.0, 0.0)  # out of reach: rejected below
    for e in (elbow, -elbow):  # the drawn elbow, or the other one when the drawn one puts the elbow in the wall
        try:
            q = tuple(_r(x, 3) for x in two_link.inverse_kinematics(foot + s * surface.t, lengths, e))
        except ValueError:
            break
        elbow = e
        if surface.normal_coordinate(planar_joint_positions(q, lengths)[1]) >= 0.05:
            break
    v_t = _r(rng.uniform(0.05, 0.15) * rng.choice([1, -1]))
    f_n = -float(rng.integers(5, 31))
    k_e = 1000.0 * float(rng.integers(10, 51))
    k_f = _r(0.05 * rng.integers(4, 21))
    k_v = float(rng.integers(15, 51))
    k_d = float(round(rng.uniform(0.7, 1.3) * hy.critical_damping(k_f, k_e)))
    delta_deg = float(rng.integers(2, 9)) * float(rng.choice([1, -1]))
    return replace(params, elbow=elbow, q=q, v_t=v_t, f_n=f_n, k_e=k_e, k_v=k_v, k_f=k_f, k_d=k_d, delta_deg=delta_deg)


def run_time(params: Params, delta: float = 0.0) -> float:
    """``SETTLE`` time constants of the slowest mode of the loop (``control.hybrid.slowest_rate``)."""
    return SETTLE / hy.slowest_rate(params.gains, params.k_e, delta)


def _path(params: Params) -> dict:
    """The configurations a check uses: q, the runs' start and points along the longer run's path
    (ValueError naming the point when one is out of reach)."""
    surface, s0 = params.surface, params.s0
    travel = abs(params.v_t) / math.cos(params.delta) * max(run_time(params), run_time(params, params.delta))
    sign = math.copysign(1.0, params.v_t)
    out = {"q (the configuration asked)": np.array(params.q)}
    for k in range(5):
        out[f"the runs' path at {k * 25} %"] = hs.configuration_on_surface(
            params.lengths, surface, s0 + sign * travel * k / 4, params.elbow)
    return out


def reject(params: Params) -> str | None:
    surface = params.surface
    line = params.line_direction
    if abs(line[1]) < math.sin(math.radians(MIN_LINE_ANGLE)):
        return (f"the surface lies within {MIN_LINE_ANGLE:g} deg of x0's direction: J and J_t (R_t and R_t^T) "
                "nearly coincide")
    if surface.normal_coordinate(np.zeros(2)) < MIN_BASE_DISTANCE:
        return f"the base is within {MIN_BASE_DISTANCE} m of the surface"
    try:
        configurations = _path(params)
    except ValueError as exc:
        return f"the runs' path leaves the workspace ({exc})"
    for name, q in configurations.items():
        if abs(math.sin(q[1])) < MIN_SIN_Q2:
            return f"{name} has |sin q2| = {abs(math.sin(q[1])):.2f} < {MIN_SIN_Q2}: too close to the singularity"
        elbow = planar_joint_positions(q, params.lengths)[1]
        if surface.normal_coordinate(elbow) < 0.05:
            return f"at {name} the elbow is inside the wall or within 5 cm of the surface"
    if abs(surface.normal_coordinate(hy.position(params.q, params.lengths))) > 2e-3:
        return "q does not put the end effector on the surface (more than 2 mm off)"
    d = params.delta
    if math.sin(d) * params.k_v * params.v_t + math.cos(d) * params.k_f * params.f_n >= 0:
        return "the misaligned run would leave the surface at the start (its first normal acceleration is outward)"
    ss = hy.misaligned_steady_state(params.v_t, params.f_n, d, params.gains)
    if not ss.contact or ss.f_n / params.f_n < CONTACT_MARGIN:
        return (f"the misaligned controller barely keeps contact: steady f_n = {ss.f_n:.2f} N against "
                f"f_d = {params.f_n:g} N")
    if reads_as_right(number_answer("f_ss", "", ss.f_n, "N"), (params.f_n,)):
        return "the misaligned steady force error does not show at 3 significant digits"
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    surface: hy.Surface
    hybrid: hy.HybridSolution
    gravity_coefficients: tuple[float, float] | None   # a4, a5 (vertical plane)
    g: np.ndarray
    t: np.ndarray
    n: np.ndarray
    J_t: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    steady: hy.MisalignedSteadyState
    f_ss: float
    v_ss: float
    mistakes: dict


def gravity_coefficients(params: Params) -> tuple[float, float] | None:
    """a4, a5 of g(q) = (a4 c1 + a5 c12, a5 c12), read off the library's model (None: horizontal plane)."""
    if not params.g0:
        return None
    mo, values = two_link.model(), params.values
    return float(mo.g_num((0.0, math.pi / 2), values)[0]), float(mo.g_num((0.0, 0.0), values)[1])


MISTAKE_TEXT = {
    # name: (library mistake, message for qd, message for tau)
    "swapped": ("swapped S_v and S_f",
                "the velocity and force directions are swapped (S_v ↔ S_f): q̇ = J_t⁻¹ S_f (0, v_t) moves along n, "
                "across the surface",
                "the velocity and force directions are swapped (S_v ↔ S_f): τ = J_tᵀ S_v (f_n, 0) + g pushes along t"),
    "base_jacobian": ("J instead of J_t",
                      "J is used in place of J_t = R_tᵀ J: q̇ = J⁻¹ S_v v_d = J⁻¹ (v_t, 0) moves along x0, not along t",
                      "J is used in place of J_t = R_tᵀ J: τ = Jᵀ S_f f_d + g = Jᵀ (0, f_n) + g pushes along y0, "
                      "not along n"),
    "inverse": ("J_t^{-1} f instead of J_t^T f", None,
                "J_t⁻¹ is used in place of J_tᵀ: τ = J_t⁻¹ S_f f_d + g (statics maps forces by the transpose)"),
    "force_sign": ("force sign flipped (surface on robot)", None,
                   "the sign of the force is flipped (f_n read as the surface's force on the robot): "
                   "τ = −J_tᵀ S_f f_d + g pulls away from the surface"),
    "n_as_t": ("n taken as the surface direction",
               "n is taken along the surface (the frame t' = −n, n' = t): q̇ = −v_t J⁻¹ n moves across the surface",
               "n is taken along the surface (the frame t' = −n, n' = t): τ = f_n Jᵀ t + g pushes along the surface"),
    "rotation": ("R_t instead of R_t^T",
                 "R_t is used in place of R_tᵀ: J_t = R_t J gives q̇ = J⁻¹ R_tᵀ S_v v_d, a motion along "
                 "(cos α, −sin α) instead of t = (cos α, sin α)",
                 "R_t is used in place of R_tᵀ: J_t = R_t J gives τ = Jᵀ R_tᵀ S_f f_d + g"),
}


def solve(params: Params) -> Solution:
    q, L = np.array(params.q), params.lengths
    surface = params.surface
    g = two_link.model().g_num(q, params.values) if params.g0 else None
    h = hy.solve(q, L, surface, params.v_t, params.f_n, g=g)
    g = np.zeros(2) if g is None else np.asarray(g, dtype=float)
    d = params.delta
    steady = hy.misaligned_steady_state(params.v_t, params.f_n, d, params.gains)
    args = (q, L, surface, params.v_t, params.f_n)
    commands = {key: hy.MISTAKES[name](*args, g=g if params.g0 else None) for key, (name, _, _) in MISTAKE_TEXT.items()}
    flipped = hy.misaligned_steady_state(params.v_t, params.f_n, -d, params.gains)
    wrong_frame = hy.Surface(surface.o, surface.alpha - 0.5 * math.pi)    # the frame of "n taken as the surface direction"
    mistakes = {
        "t": (("reversed", "this is −t: t is fixed by n = t turned by +90°, (t, n) right-handed, with n toward the robot",
               -surface.t),
              ("normal", "this is n, the normal: t is along the surface", surface.n)),
        "n": (("into_wall", "this is −n: n points out of the surface toward the robot (the base's side)", -surface.n),
              ("tangent", "this is the surface direction t: n is normal to the surface", surface.t)),
        "J_t": (("base", "this is J, in frame 0: the task-frame Jacobian is J_t = R_tᵀ J", h.J),
                ("rotation", "this is R_t J: the task coordinates are x = R_tᵀ (p − o), so J_t = R_tᵀ J", h.R_t @ h.J),
                ("n_as_t", "this is the Jacobian of the frame t' = −n, n' = t (n taken along the surface)",
                 hy.task_rotation(wrong_frame).T @ h.J)),
        "qd": tuple((key, text, commands[key].qd) for key, (_, text, _) in MISTAKE_TEXT.items() if text),
        "tau": tuple((key, text, commands[key].tau) for key, (_, _, text) in MISTAKE_TEXT.items())
               + ((("no_gravity", "the gravity term g(q) is missing: τ = J_tᵀ S_f f_d holds the force but not the arm",
                    h.tau_force),) if params.g0 else ()),
        "f_ss": (("no_error", "this is f_d: with a misaligned frame the force loop settles with an error (sliding "
                  "along t needs a motion along n', which the damping k_d resists)", params.f_n),
                 ("no_damping", "this is f_d / cos δ: the damping term (k_d/k_f) v_t sin δ / cos² δ is missing",
                  hy.misaligned_steady_state(0.0, params.f_n, d, params.gains).f_n),
                 *((("delta_sign", "the sign of δ is flipped: the controller's t' = cos δ t + sin δ n",
                     flipped.f_n),) if flipped.contact else ())),
    }
    return Solution(surface, h, gravity_coefficients(params), g, surface.t, surface.n, h.J_t, h.qd, h.tau, steady,
                    steady.f_n, steady.v_t, mistakes)


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
def _pinocchio(params: Params) -> pin.Model:
    robot = planar_2r()
    builder = PinocchioBuilder(robot.table, robot.links, robot.params)
    by_name = {"m1": params.masses[0], "m2": params.masses[1], "l1": params.lengths[0], "l2": params.lengths[1],
               "d1": params.com[0], "d2": params.com[1], "I_1x": 0.0, "I_1z": params.inertia[0], "I_2x": 0.0,
               "I_2z": params.inertia[1]}
    model = builder.model({s: by_name[s.name] for s in robot.params})
    model.gravity.linear = np.array([0.0, -params.g0, 0.0])
    return model


def printed_gravity(coefficients, q) -> np.ndarray:
    """g(q) = (a4 c1 + a5 c12, a5 c12) of the statement (zero in a horizontal plane)."""
    if coefficients is None:
        return np.zeros(2)
    a4, a5 = coefficients
    c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
    return np.array([a4 * c1 + a5 * c12, a5 * c12])


def _fd_task_jacobian(q, lengths, surface: hy.Surface, h: float = FD_STEP) -> np.ndarray:
    """Central differences of x(q) = R_t^T (p(q) - o), p from the drawing's geometry (not the library's)."""
    x = lambda qq: surface.R.T @ (planar_joint_positions(qq, lengths)[-1] - surface.o)  # noqa: E731
    return np.column_stack([(x(q + h * e) - x(q - h * e)) / (2 * h) for e in np.eye(2)])


def verify(params: Params, sol: Solution) -> list[Check]:
    checks = []
    q, L = np.array(params.q), params.lengths
    # 1. the directions against the line of the data (the solution's t, and its n against t turned by +90 deg)
    frame = hy.Surface(sol.surface.o, math.atan2(sol.t[1], sol.t[0]))
    p_b = params.p_b if params.given == "points" else np.array(params.p_a) + params.line_direction
    geometry = hy.check_directions(frame, params.p_a, p_b, (0.0, 0.0))
    side = geometry.pop("robot side")
    geometry["n vs t turned by +90 deg"] = float(np.abs(np.asarray(sol.n) - frame.n).max())
    worst = max(geometry.values())
    checks.append(Check("directions vs the line's geometry", bool(worst <= DIRECTION_BOUND and side > 0),
                        f"t and n against the line through the data's {'two points' if params.given == 'points' else 'point and angle'}: "
                        + ", ".join(f"{k} {v:.1e}" for k, v in geometry.items())
                        + f" (bound {DIRECTION_BOUND:g}); the base at n.(0 - o) = {side:.4f} m > 0", worst, DIRECTION_BOUND))
    # 2. J_t by finite differences of the geometry
    err = max(float(np.abs(np.asarray(sol.J_t) - _fd_task_jacobian(q, L, frame)).max()),
              hy.check_task_jacobian(q, L, sol.surface))
    checks.append(Check("J_t vs finite differences", bool(err <= FD_BOUND),
                        f"central differences (step {FD_STEP:g}) of R_tᵀ (p(q) − o) with p from the drawing's geometry: "
                        f"max |J_t − J_fd| = {err:.1e} m (bound {FD_BOUND:g})", err, FD_BOUND))
    # 3. the command recomputed in frame 0
    command = replace(sol.hybrid, qd=np.asarray(sol.qd), tau=np.asarray(sol.tau))
    errors = hy.check_command(command, sol.surface, sol.g if params.g0 else None)
    err = max(errors["velocity"] / abs(params.v_t), errors["force"] / abs(params.f_n))
    checks.append(Check("command recomputed in frame 0", bool(err <= COMMAND_BOUND),
                        f"J q̇ against v_t t: {errors['velocity']:.1e} m/s; Jᵀ⁻¹ (τ − g) against f_n n: "
                        f"{errors['force']:.1e} N; relative {err:.1e} (bound {COMMAND_BOUND:g})", err, COMMAND_BOUND))
    # 4. gravity: the printed coefficients and g(q) against Pinocchio
    model = _pinocchio(params)
    data = model.createData()
    rng = np.random.default_rng(14)
    points = [q] + [rng.uniform(-math.pi, math.pi, 2) for _ in range(4)]
    scale = max(1.0, params.g0 * sum(params.masses) * sum(L))
    worst = max(float(np.abs(printed_gravity(sol.gravity_coefficients, x)
                             - np.array(pin.computeGeneralizedGravity(model, data, x))).max()) for x in points) / scale
    worst = max(worst, float(np.abs(sol.g - np.array(pin.computeGeneralizedGravity(model, data, q))).max()) / scale)
    checks.append(Check("gravity vs Pinocchio", bool(worst <= GRAVITY_BOUND),
                        f"g(q) of the printed coefficients at q and 4 random configurations, and the g(q) in τ, against "
                        f"Pinocchio's generalized gravity: max relative difference {worst:.1e} (bound {GRAVITY_BOUND:g})",
                        worst, GRAVITY_BOUND))
    checks.extend(_verify_runs(params, sol))
    return checks


def simulate(params: Params, delta: float = 0.0, samples: int = SAMPLES) -> hs.HybridRun:
    """The whole arm under the hybrid law against the elastic surface, from rest on it at q0 (``hybrid_sim``)."""
    return hs.simulate_hybrid(params.lengths, params.values, params.surface, params.k_e, params.gains, params.v_t,
                              params.f_n, params.q0, run_time(params, delta), delta=delta, samples=samples)


def _verify_runs(params: Params, sol: Solution) -> list[Check]:
    checks = []
    run = simulate(params)
    reached = hs.check_hybrid(run, params.v_t, params.f_n)
    err = max(reached["v_t error"] / abs(params.v_t), reached["f_n error"] / abs(params.f_n),
              reached["v_n error"] / abs(params.v_t))
    lifted = float(run.x_n.max())
    checks.append(Check("simulated sliding speed and force", bool(err <= RUN_BOUND and lifted <= CONTACT_BOUND),
                        f"2R under the hybrid law against the surface of stiffness k_e = {params.k_e:g} N/m, from rest on it "
                        f"({run.t.size} samples over {run.t[-1]:.3f} s): xd_t = {reached['v_t reached']:.6f} m/s, "
                        f"f_n = {reached['f_n reached']:.5f} N over the last 10 %; relative error {err:.1e} "
                        f"(bound {RUN_BOUND:g}); highest x_n {lifted:.1e} m (in contact)", err, RUN_BOUND))
    d = params.delta
    run = simulate(params, d)
    reached = hs.check_hybrid(run, params.v_t, params.f_n, d, params.gains)
    err = max(abs(reached["f_n reached"] - sol.f_ss) / abs(params.f_n),
              abs(reached["v_t reached"] - sol.v_ss) / abs(params.v_t), reached["v_n error"] / abs(params.v_t))
    checks.append(Check("simulated misaligned frame vs the closed form", bool(err <= RUN_BOUND),
                        f"the same run with the controller's frame turned by δ = {params.delta_deg:g}° "
                        f"({run.t[-1]:.3f} s): f_n = {reached['f_n reached']:.5f} N, xd_t = {reached['v_t reached']:.6f} m/s "
                        f"reached, against f_n,ss = {sol.f_ss:.5f} N, xd_t,ss = {sol.v_ss:.6f} m/s; relative error "
                        f"{err:.1e} (bound {RUN_BOUND:g})", err, RUN_BOUND))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.hybrid)
# ---------------------------------------------------------------------------------------------------
def _answers(params: Params, sol: Solution):
    mk = sol.mistakes
    return (
        with_mistakes(vector_answer("t", r"\boldsymbol t \text{ (frame 0)}", sol.t, "", note="unit vector along the surface"),
                      *mk["t"]),
        with_mistakes(vector_answer("n", r"\boldsymbol n \text{ (frame 0)}", sol.n, "", note="unit normal toward the robot"),
                      *mk["n"]),
        with_mistakes(vector_answer("J_t", r"\boldsymbol J_t(\boldsymbol q)", sol.J_t, "m", matrix=True, note="row by row"),
                      *mk["J_t"]),
        with_mistakes(vector_answer("qd", r"\dot{\boldsymbol q}", sol.qd, "rad/s"), *mk["qd"]),
        with_mistakes(vector_answer("tau", r"\boldsymbol\tau \text{ (static)}", sol.tau, "N m"), *mk["tau"]),
        with_mistakes(number_answer("f_ss", r"f_{n,ss} \text{ (misaligned frame)}", sol.f_ss, "N",
                                    note="the force the robot applies on the surface, along the true n"), *mk["f_ss"]),
    )


def data(params: Params, sol: Solution) -> dict:
    surface = {"given": params.given, "friction": "none",
               "convention": "n: unit normal toward the base (the robot's side); t: n turned by -90 deg, so (t, n) "
                             "right-handed and n = t turned by +90 deg",
               "k_e": params.k_e, "elastic_force": "f_n = k_e x_n for x_n = n.(p - o) < 0, else 0 (robot on surface)"}
    if params.given == "points":
        surface.update(p_a=list(params.p_a), p_b=list(params.p_b))
    else:
        surface.update(o=list(params.p_a), beta_deg=params.beta_deg)
    out = {
        "robot": "2R", "plane": "vertical" if params.g0 else "horizontal", "g0": params.g0,
        "gravity": "-y0" if params.g0 else None,
        "link_lengths": list(params.lengths), "masses": list(params.masses), "com_distances": list(params.com),
        "inertias": list(params.inertia), "elbow": params.elbow,
        "gravity_model": "g = (a4 c1 + a5 c12, a5 c12)" if params.g0 else "g = 0",
        "surface": surface,
        "q": list(params.q),
        "task": {"v_t": params.v_t, "f_n": params.f_n,
                 "f": "the force the robot applies on the surface, task frame; pushing is f_n < 0",
                 "S_v": [[1.0, 0.0], [0.0, 0.0]], "S_f": [[0.0, 0.0], [0.0, 1.0]]},
        "controller": {"law": "tau = M J_t^-1 (a - Jdot_t qd) + c + g + J_t^T f, "
                              "a = S_v k_v (v_d - xd) + S_f (k_f (f_d - f) - k_d xd)",
                       "k_v": params.k_v, "k_f": params.k_f, "k_d": params.k_d, "delta_deg": params.delta_deg,
                       "misaligned_frame": "t' = cos(delta) t + sin(delta) n, n' = -sin(delta) t + cos(delta) n"},
        "simulation": {"start": "at rest on the surface at p0 = o + s0 t (p(q) projected on the surface)",
                       "s0": round(params.s0, 12), "t_final_aligned": round(run_time(params), 12),
                       "t_final_misaligned": round(run_time(params, params.delta), 12)},
        "figure_alt": words.figure_alt(params),
    }
    if sol.gravity_coefficients is not None:
        out["gravity_coefficients"] = [round(a, 6) for a in sol.gravity_coefficients]
    return out


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))
