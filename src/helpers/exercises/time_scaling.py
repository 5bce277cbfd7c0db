"""Family ex6: uniform time scaling of a rest-to-rest trajectory under joint torque bounds.

A draw is a 2-DOF robot of a plane, RR or RP (the DH tables and links of ``families.fault``:
``structure``, ``model``), in a vertical plane (gravity along -y_0) or a horizontal one, moving
rest to rest from q_start to q_end in a nominal duration T along a cubic or quintic timing law,
with torque (force) bounds |tau_i(t)| <= tau_max,i for every t in [0, T]. The mathematics is
``helpers.control.time_scaling``: tau(s; T) = a(s)/T^2 + g(s), the bound per joint and instant
T >= T_i(s), T* = max T_i(s).

Asked: tau at t = 0, T/2, T for the nominal T; the minimum duration T* of a uniform scaling at
which every bound holds; the joint that reaches its bound and the instant t* = s* T*; tau(t*).

Rejected: gravity alone at or above a bound somewhere on the path (no duration helps); two
joints whose durations T_i lie within ``MARGIN`` (2 %) of each other, or one joint reaching within
2 % of its bound at two separate instants (the binding joint or instant would be ambiguous); a
T*/T outside [1/3, 3] (the nominal duration would say nothing).

Verified without the closed form: Pinocchio's RNEA (a second dynamics, on the same DH data) along
the scaled trajectory, whose velocity and acceleration are differentiated here by hand in t (not
through s), densely sampled; a bisection on T of "every sampled |tau_i| <= tau_max,i" that finds
T* again; at T* the binding joint touches its bound to 1e-6 at t*, no bound is violated for
several T >= T*, and one is for T slightly below T*.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin

from helpers.control import time_scaling as ts
from helpers.statements.planar_pair import figure_points, latex_pair
from helpers.statements.wording import num, plain_text, row, verified_list
from helpers.exercises.variant import Variant
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.robots import planar_pair as pair
from helpers.robots.pinocchio_model import PinocchioBuilder

KEY = "ex6"
TITLE = "Minimum time scaling under torque bounds"
STRUCTURES = ("RR", "RP")
GRAVITY = "-y0"                    # the downward direction of a vertical plane (the xy plane of frame 0)
MARGIN = 0.02                      # a rival joint or instant within 2 % of T* makes the binding ambiguous
RATIO = (1 / 3, 3.0)               # the accepted range of T*/T
DENSE = 2001                       # samples of [0, T] in the Pinocchio checks
BISECTION_SAMPLES = 1001           # samples of [0, T] in the bisection's feasibility test
TOUCH = 1e-6                       # |tau_i*(t*)| = tau_max,i* to this (relative), and no sample above
BISECTION_BOUND = 1e-4             # |T_bisection - T*| / T*: a sampled maximum is below the continuous one
PROFILE_BOUND = 1e-9               # library vs Pinocchio torques, relative to tau_max
ABOVE = (1.0, 1.001, 1.01, 1.1, 1.5, 2.0, 3.0, 10.0)   # the durations T/T* at which no bound may be violated
BELOW = 1 - 1e-3                   # and T/T* at which one must be


@dataclass(frozen=True)
class Params:
    kinds: str
    gravity: str | None               # "-y0" or None (a horizontal plane)
    values: tuple[float, ...]         # link parameters in the order of pair.structure(kinds).params
    q_start: tuple[float, float]
    q_end: tuple[float, float]
    law: str                          # "cubic" or "quintic"
    T: float                          # the nominal duration [s]
    tau_max: tuple[float, float]      # N m for a revolute joint, N for a prismatic one
    g0: float = 9.81

    def __post_init__(self):
        if self.kinds not in STRUCTURES:
            raise ValueError(f"kinds must be one of {STRUCTURES}, got {self.kinds!r}")
        if self.gravity not in (None, GRAVITY):
            raise ValueError(f"gravity must be {GRAVITY!r} or None, got {self.gravity!r}")
        ts.timing_law(self.law)
        if not (math.isfinite(self.T) and self.T > 0):
            raise ValueError(f"T must be > 0, got {self.T!r}")

    def value_dict(self) -> dict:
        return {**dict(zip(pair.structure(self.kinds).params, self.values)), pair.G0: self.g0}

    @property
    def path(self) -> ts.RestToRest:
        return ts.RestToRest(self.q_start, self.q_end, self.law)


def dynamics(params: Params) -> ts.Dynamics:
    return ts.Dynamics.of(pair.model(params.kinds, params.gravity), params.value_dict())


def units_of(kinds: str) -> tuple[str, str]:
    return tuple("N m" if k == "R" else "N" for k in kinds)


def _vector_unit(kinds: str) -> str:
    u = units_of(kinds)
    return u[0] if u[0] == u[1] else f"({u[0]}, {u[1]})"


def _r(x: float, digits: int = 2) -> float:
    return float(round(float(x), digits))


def _sig2(x: float) -> float:
    return float(f"{x:.2g}")


def draw(rng: np.random.Generator) -> Params:
    kinds = str(rng.choice(STRUCTURES, p=[0.6, 0.4]))
    S = pair.structure(kinds)
    gravity = GRAVITY if rng.random() < 0.65 else None
    lengths = {pair.l1: _r(rng.uniform(0.4, 1.0)), pair.l2: _r(rng.uniform(0.4, 1.0))}
    if kinds == "RP":  # the extents of the links for their centres of mass and inertias
        lengths = {pair.l1: _r(rng.uniform(0.4, 0.8)), pair.l2: _r(rng.uniform(0.3, 0.6))}
    values: list[float] = []
    for p in S.params:
        if p in lengths:
            values.append(lengths[p])
        elif p in (pair.m1, pair.m2):
            values.append(_r(rng.uniform(2.0, 8.0) if p == pair.m1 else rng.uniform(0.5, 4.0)))
        elif p in (pair.d_c1, pair.d_c2):
            values.append(_r(rng.uniform(0.3, 0.7) * lengths[pair.l1 if p == pair.d_c1 else pair.l2]))
        else:  # I_ci: a rod of the link's mass and extent, about its centre
            mass = values[S.params.index(pair.m1 if p == pair.I_c1 else pair.m2)]
            values.append(_r(mass * lengths[pair.l1 if p == pair.I_c1 else pair.l2] ** 2 / 12, 3))
    q_start = [_r(rng.uniform(-1.5, 1.5)), _r(rng.uniform(-1.5, 1.5))]
    q_end = [_r(q_start[i] + rng.choice([-1, 1]) * rng.uniform(0.5, 1.8)) for i in range(2)]
    if kinds == "RP":  # q2 is the extension of the arm beyond the axis of joint 1, in [0.3, 1.0] m
        q_start[1] = _r(rng.uniform(0.3, 1.0))
        q_end[1] = _r(rng.uniform(0.3, 1.0))
    law = str(rng.choice(tuple(ts.LAWS)))
    T = _r(rng.uniform(0.8, 2.5), 1)
    draft = Params(kinds, gravity, tuple(values), tuple(q_start), tuple(q_end), law, T, (1.0, 1.0))
    if np.allclose(q_start, q_end):
        return draft  # rejected below
    a, g = ts.torque_terms(dynamics(draft), draft.path, np.linspace(0.0, 1.0, 51))
    peak = np.abs(ts.scaled_torque(a, g, T)).max(axis=0)
    g_max = np.abs(g).max(axis=0)
    tau_max = tuple(_sig2(max(peak[i] * rng.uniform(0.5, 1.5), g_max[i] * rng.uniform(0.9, 2.0))) for i in range(2))
    return Params(kinds, gravity, tuple(values), tuple(q_start), tuple(q_end), law, T, tau_max)


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Solution:
    scaling: ts.Scaling
    tau_nominal: tuple[tuple[float, ...], ...]   # tau at s = 0, 1/4, 1/2 (SAMPLES) for the nominal T
    a: tuple[tuple[float, ...], ...]              # a(s) at SAMPLES
    g: tuple[tuple[float, ...], ...]              # g(s) at SAMPLES
    grid_bounds: np.ndarray                       # T_i(s) on the library's grid (rows: s)


SAMPLES = (0.0, 0.25, 0.5)


@lru_cache(maxsize=64)
def solve(params: Params) -> Solution:
    dyn, path = dynamics(params), params.path
    scaling = ts.minimum_duration(dyn, path, params.tau_max)
    a, g = ts.torque_terms(dyn, path, SAMPLES)
    tau = ts.scaled_torque(a, g, params.T)
    s = np.linspace(0.0, 1.0, ts.GRID)
    bounds = ts.duration_bounds(*ts.torque_terms(dyn, path, s), params.tau_max)
    as_tuples = lambda x: tuple(tuple(float(v) for v in r) for r in x)  # noqa: E731
    return Solution(scaling, as_tuples(tau), as_tuples(a), as_tuples(g), bounds)


def reject(params: Params) -> str | None:
    if np.allclose(params.q_start, params.q_end):
        return "q_end equals q_start: no motion"
    for i in range(2):
        if abs(params.q_end[i] - params.q_start[i]) < 0.1:
            return f"joint {i + 1} moves by less than 0.1 (rad or m): hardly a motion to scale"
    a, g = ts.torque_terms(dynamics(params), params.path, np.linspace(0.0, 1.0, ts.GRID))
    ratio = ts.gravity_margin(g, params.tau_max)
    for i in range(2):
        if ratio[i] >= 1:
            return (f"gravity alone meets or exceeds the bound of joint {i + 1} (max |g_{i + 1}| / tau_max,{i + 1} = "
                    f"{ratio[i]:.3f}): no duration helps")
    sol = solve(params)
    sc = sol.scaling
    other = 1 - sc.joint
    if sc.T_joint[other] >= (1 - MARGIN) * sc.T_star:
        return (f"ambiguous binding joint: T_1 = {sc.T_joint[0]:.4f} s and T_2 = {sc.T_joint[1]:.4f} s lie within "
                f"{MARGIN:.0%} of each other")
    s = np.linspace(0.0, 1.0, ts.GRID)
    column = sol.grid_bounds[:, sc.joint]
    for k in ts.local_maxima(column):
        if abs(s[k] - sc.s_star) > 0.02 and column[k] >= (1 - MARGIN) * sc.T_star:
            return (f"ambiguous instant: joint {sc.joint + 1} comes within {MARGIN:.0%} of its bound at s = "
                    f"{sc.s_star:.3f} and at s = {s[k]:.3f}")
    ratio_T = sc.T_star / params.T
    if not RATIO[0] <= ratio_T <= RATIO[1]:
        return f"T*/T = {ratio_T:.2f} outside [{RATIO[0]:.2f}, {RATIO[1]:g}]: the nominal duration says nothing"
    return None


# ---------------------------------------------------------------------------------------------------
# Answers and their typical mistakes
# ---------------------------------------------------------------------------------------------------
def _answers(params: Params, sol: Solution) -> tuple:
    dyn, path, sc = dynamics(params), params.path, sol.scaling
    T, unit = params.T, _vector_unit(params.kinds)
    out = []
    labels = {0.0: r"\boldsymbol\tau(0)", 0.25: r"\boldsymbol\tau(T/4)", 0.5: r"\boldsymbol\tau(T/2)"}
    for k, (s, name) in enumerate(zip(SAMPLES, ("tau_0", "tau_quarter", "tau_half"))):
        a, g = np.array(sol.a[k]), np.array(sol.g[k])
        # tau(0) is 0 when the motion starts at rest where gravity does not load: 0 at the size of the torques
        answer = vector_answer(name, labels[s], sol.tau_nominal[k], unit, rtol=1e-3,
                               scale=float(np.max(np.abs(sol.tau_nominal))),
                               note=f"for the nominal duration T = {T:g} s")
        out.append(with_mistakes(
            answer,
            ("scaled_by_T", "the inertial part is divided by T, not T²: q̈ = q''(s)/T² and c grows with q̇², so "
                            "both scale as 1/T²", a / T + g),
            ("gravity_dropped", "gravity is missing: τ = (M q'' + c)/T² + g(q), and g(q) does not scale with T", a / T ** 2),
            ("gravity_scaled", "gravity is divided by T² too: only M q'' + c scale with the duration, g(q) does not",
             (a + g) / T ** 2)))
    no_g = ts.duration_without_gravity(dyn, path, params.tau_max)
    linear = ts.duration_linear_in_T(dyn, path, params.tau_max)
    all_scaled = ts.duration_scaling_nominal(dyn, path, params.tau_max, params.T)
    out.append(with_mistakes(
        number_answer("T_star", r"T^*", sc.T_star, "s", rtol=1e-3, atol=1e-4),
        ("gravity_dropped", "this is the T* of the inertial part alone: the bound is on a/T² + g, so it is "
                            "T² ≥ |a_i| / (τ_max,i ∓ g_i), not |a_i| / τ_max,i", no_g[0]),
        ("linear_in_T", "the bound is solved as if τ = a/T + g: the inertial torque scales with 1/T², so take the "
                        "square root", linear[0]),
        ("all_scaled", "the whole torque is scaled by (T/T')², gravity included: T' = T √(max|τ_i|/τ_max,i) holds "
                       "only without gravity", all_scaled[0]),
        ("nominal_T", "this is the nominal duration T: the question asks the minimum one", params.T)))
    out.append(with_mistakes(
        number_answer("joint", r"\text{binding joint } i^*", sc.joint + 1, rtol=0.0, atol=0.01,
                      note="1 or 2: the joint whose bound is reached at T*"),
        ("gravity_dropped", "this joint binds when gravity is left out: with gravity, compare "
                            "T_i = max_s √(|a_i| / (τ_max,i ∓ g_i)) joint by joint", no_g[1] + 1),
        ("all_scaled", "this joint has the largest ratio max|τ_i| / τ_max,i at the nominal T, but gravity does not "
                       "scale: compare T_i = max_s √(|a_i| / (τ_max,i ∓ g_i))", all_scaled[1] + 1)))
    out.append(with_mistakes(
        number_answer("t_star", r"t^* = s^* T^*", sc.t_star, "s", rtol=1e-3, atol=1e-3,
                      note="the instant of the scaled motion, from its start"),
        ("nominal_time", "this is the instant s* T on the nominal motion: on the scaled one it is s* T*",
         sc.s_star * params.T),
        ("normalized", "this is s* = t*/T*, the normalized time: give the instant in seconds", sc.s_star)))
    a_star, g_star = (x[0] for x in ts.torque_terms(dyn, path, [sc.s_star]))
    out.append(with_mistakes(
        vector_answer("tau_star", r"\boldsymbol\tau(t^*)", sc.tau_star, unit, rtol=1e-3,
                      note="both joints, on the scaled motion of duration T*"),
        ("nominal_duration", "this is τ at s* on the nominal motion (duration T): evaluate it at T*",
         ts.scaled_torque(a_star, g_star, params.T)),
        ("gravity_dropped", "gravity is missing: τ(t*) = a(s*)/T*² + g(q(s*))", a_star / sc.T_star ** 2)))
    return tuple(out)


# ---------------------------------------------------------------------------------------------------
# Verification: Pinocchio and a bisection, without the closed form
# ---------------------------------------------------------------------------------------------------
def _timing(law: str, t: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """p, dp/dt, d^2p/dt^2 of the timing law as functions of t (typed here in t, not taken from the library)."""
    if law == "cubic":
        return (3 * t**2 / T**2 - 2 * t**3 / T**3, 6 * t / T**2 - 6 * t**2 / T**3, 6 / T**2 - 12 * t / T**3)
    return (10 * t**3 / T**3 - 15 * t**4 / T**4 + 6 * t**5 / T**5,
            30 * t**2 / T**3 - 60 * t**3 / T**4 + 30 * t**4 / T**5,
            60 * t / T**3 - 180 * t**2 / T**4 + 120 * t**3 / T**5)


class Reference:
    """Pinocchio's RNEA along the trajectory q(t) = q_start + (q_end - q_start) p(t/T) of duration T."""

    def __init__(self, params: Params):
        S = pair.structure(params.kinds)
        self.params = params
        self.model = PinocchioBuilder(S.table, list(S.links), S.params).model(list(params.values))
        down = np.array(pair.UNIT_VECTORS[params.gravity], dtype=float) if params.gravity else np.zeros(3)
        self.model.gravity = pin.Motion(params.g0 * down, np.zeros(3))
        self.data = self.model.createData()

    def torques(self, T: float, t: np.ndarray) -> np.ndarray:
        p, dp, ddp = _timing(self.params.law, np.asarray(t, dtype=float), T)
        q0, dq = np.array(self.params.q_start), np.subtract(self.params.q_end, self.params.q_start)
        q, qd, qdd = (q0 * (k == 0) + np.multiply.outer(f, dq) for k, f in enumerate((p, dp, ddp)))
        model, data = self.model, self.data
        return np.array([pin.rnea(model, data, *x) for x in zip(q, qd, qdd)])

    def worst_ratio(self, T: float, samples: int = DENSE, extra=()) -> np.ndarray:
        """max over samples of |tau_i(t)| / tau_max,i per joint, on a uniform grid of [0, T] (and ``extra`` t)."""
        t = np.r_[np.linspace(0.0, T, samples), np.asarray(extra, dtype=float)]
        return np.abs(self.torques(T, t)).max(axis=0) / np.array(self.params.tau_max)

    def feasible(self, T: float) -> bool:
        return bool((self.worst_ratio(T, BISECTION_SAMPLES) <= 1.0).all())

    def bisection(self, rtol: float = 1e-10) -> tuple[float, int]:
        """The shortest feasible duration by bisection, bracketed by halving/doubling the nominal T."""
        lo = hi = self.params.T
        if self.feasible(hi):
            while self.feasible(lo):
                hi, lo = lo, lo / 2
        else:
            while not self.feasible(hi):
                lo, hi = hi, hi * 2
        steps = 0
        while hi - lo > rtol * hi:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if self.feasible(mid) else (mid, hi)
            steps += 1
        return hi, steps


def verify(params: Params, sol: Solution) -> list[Check]:
    ref, sc, checks = Reference(params), sol.scaling, []
    tau_max = np.array(params.tau_max)
    # 1. the torque profile for the nominal T: answers and the library's dense profile vs RNEA
    t = np.linspace(0.0, params.T, DENSE)
    pin_tau = ref.torques(params.T, t)
    a, g = ts.torque_terms(dynamics(params), params.path, t / params.T)
    lib_tau = ts.scaled_torque(a, g, params.T)
    answers = np.array(sol.tau_nominal)
    err = max(float((np.abs(lib_tau - pin_tau) / tau_max).max()),
              float((np.abs(answers - ref.torques(params.T, np.array(SAMPLES) * params.T)) / tau_max).max()))
    checks.append(Check("tau(t) vs Pinocchio RNEA", err <= PROFILE_BOUND,
                        f"max |tau - tau_RNEA| / tau_max = {err:.1e} over {DENSE} samples of [0, T] and the answers at "
                        f"t = 0, T/4, T/2 (bound {PROFILE_BOUND:g})", err, PROFILE_BOUND))
    # 2. T* again by bisection on sampled RNEA torques
    T_bis, steps = ref.bisection()
    rel = abs(T_bis - sc.T_star) / sc.T_star
    checks.append(Check("T* vs a bisection on T", rel <= BISECTION_BOUND,
                        f"bisection ({steps} steps, {BISECTION_SAMPLES} RNEA samples a duration): T = {T_bis:.8f} s, "
                        f"T* = {sc.T_star:.8f} s, relative difference {rel:.1e} (bound {BISECTION_BOUND:g})",
                        rel, BISECTION_BOUND))
    # 3. at T*, the binding joint touches its bound at t*, and nothing exceeds a bound
    tau_at = ref.torques(sc.T_star, np.array([sc.t_star]))[0]
    touch = abs(abs(tau_at[sc.joint]) - tau_max[sc.joint]) / tau_max[sc.joint]
    worst = float(ref.worst_ratio(sc.T_star, extra=[sc.t_star]).max()) - 1.0
    star_err = float((np.abs(tau_at - np.array(sc.tau_star)) / tau_max).max())
    ok = touch <= TOUCH and worst <= TOUCH and star_err <= TOUCH
    checks.append(Check("binding joint touches its bound at t*", ok,
                        f"RNEA at t* = {sc.t_star:.6f} s: ||tau_{sc.joint + 1}| - tau_max| / tau_max = {touch:.1e}, "
                        f"|tau(t*) - answer| / tau_max = {star_err:.1e}; max over {DENSE} samples of |tau_i| / tau_max,i "
                        f"- 1 = {worst:.1e} (bound {TOUCH:g})", float(max(touch, worst, star_err)), TOUCH))
    # 4. no bound violated for T >= T*, one violated just below
    above = max(float(ref.worst_ratio(k * sc.T_star).max()) for k in ABOVE) - 1.0
    below = float(ref.worst_ratio(BELOW * sc.T_star, extra=[sc.s_star * BELOW * sc.T_star]).max()) - 1.0
    ok = above <= TOUCH and below > 0
    checks.append(Check("bounds hold exactly for T >= T*", ok,
                        f"RNEA on {DENSE} samples at T = T* x {', '.join(f'{k:g}' for k in ABOVE)}: max |tau_i| / tau_max,i "
                        f"- 1 = {above:.1e} (bound {TOUCH:g}); at T = {BELOW:g} T* a bound is exceeded by {below:.1e}",
                        max(above, 0.0), TOUCH))
    return checks


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return Variant(KEY, seed, title(params), data(params), statement(params), solution_text(params, solution, checks),
                   _answers(params, solution), tuple(checks), draw_figure=lambda fig: draw_figure(fig, params))


def title(params: Params) -> str:
    plane = "vertical plane" if params.gravity else "horizontal plane"
    return f"Minimum time scaling under torque bounds: {params.kinds}, {params.law}, {plane}"


# ---------------------------------------------------------------------------------------------------
# Data, figure, statement, solution
# ---------------------------------------------------------------------------------------------------
def figure_alt(params: Params) -> str:
    where = "in a vertical plane, gravity pointing down" if params.gravity else "in a horizontal plane, no gravity"
    return (f"The {params.kinds} robot {where}, drawn at its start configuration q = ({params.q_start[0]:g}, "
            f"{params.q_start[1]:g}) in full and, faded, at its end configuration q = ({params.q_end[0]:g}, "
            f"{params.q_end[1]:g}), with the centres of mass as red dots")


def data(params: Params) -> dict:
    S = pair.structure(params.kinds)
    units = units_of(params.kinds)
    rows = [{"alpha": plain_text(r.alpha), "a": plain_text(r.a), "d": plain_text(r.d), "theta": plain_text(r.theta),
             "joint": r.joint} for r in S.table.rows]
    return {"robot": params.kinds, "plane": "vertical" if params.gravity else "horizontal", "gravity": params.gravity,
            "g0": params.g0 if params.gravity else 0.0, "dh": rows,
            "links": [{"m": plain_text(L.m), "r_c": [plain_text(x) for x in L.r_c],
                       "I_c": [[plain_text(x) for x in r] for r in L.I_c.tolist()]} for L in S.links],
            "values": {s.name: v for s, v in zip(S.params, params.values)},
            "trajectory": {"law": params.law, "p(s)": _law_text(params.law),
                           "q_start": list(params.q_start), "q_end": list(params.q_end), "T": params.T,
                           "rest_to_rest": True, "scaling": "uniform: q(t) = q(s), s = t/T"},
            "tau_max": list(params.tau_max), "tau_units": list(units),
            "convention": "|tau_i(t)| <= tau_max_i for every t in [0, T] (continuous time, ends included)",
            "figure_alt": figure_alt(params)}


def draw_figure(fig, params: Params) -> None:
    """The robot at q_start (full) and q_end (faded), in its plane (``ui.drawing.draw_two_joint_robot``)."""
    from helpers.ui.drawing import draw_two_joint_robot

    ax = fig.add_subplot()
    limits = []
    for q, alpha in ((params.q_end, 0.3), (params.q_start, 1.0)):
        pts = figure_points(params, q)
        artists = draw_two_joint_robot(ax, params.kinds, pts["base"], pts["joint2"], pts["tip"], pts["axes"],
                                       pts["coms"], pts["gravity"] if alpha == 1.0 else None, annotate=alpha == 1.0)
        for artist in artists:
            artist.set_alpha(alpha)
        limits.append((*ax.get_xlim(), *ax.get_ylim()))
    L = np.array(limits)
    ax.set_xlim(L[:, 0].min(), L[:, 1].max())
    ax.set_ylim(L[:, 2].min(), L[:, 3].max())
    ax.set_title("start (full) and end (faded)", fontsize=10)


def _law_text(law: str) -> str:
    """p(s) in plain syntax (also valid LaTeX)."""
    return "3*s^2 - 2*s^3" if law == "cubic" else "10*s^3 - 15*s^4 + 6*s^5"


def statement(params: Params) -> str:
    S = pair.structure(params.kinds)
    table = [r"| $i$ | joint | $\alpha_i$ | $a_i$ | $d_i$ | $\theta_i$ |", "|:-:|:-:|:-:|:-:|:-:|:-:|"]
    for i, r in enumerate(S.table.rows, start=1):
        table.append(f"| {i} | {'revolute' if r.joint == 'R' else 'prismatic'} | ${latex_pair(r.alpha)}$ | "
                     f"${latex_pair(r.a)}$ | ${latex_pair(r.d)}$ | ${latex_pair(r.theta)}$ |")
    values = ", ".join(f"${latex_pair(s)} = {v:g}$" for s, v in zip(S.params, params.values))
    u1, u2 = units_of(params.kinds)
    if params.gravity:
        where = (r"in a vertical plane (the $x_0 y_0$ plane of frame 0): gravity acts along $-\boldsymbol y_0$ with "
                 rf"$g_0 = {params.g0:g}$ m/s²")
    else:
        where = r"in a horizontal plane (the $x_0 y_0$ plane of frame 0): no gravity acts"
    qu = "rad" if params.kinds == "RR" else "(rad, m)"
    return (f"A planar {params.kinds} robot moves {where}. Its Denavit-Hartenberg table (standard convention, joint "
            f"variables $q_1, q_2$):\n\n" + "\n".join(table) + "\n\n"
            f"Links: {S.assumptions}. Values (SI units: kg, m, kg m²): {values}.\n\n"
            f"It moves rest to rest from $\\boldsymbol q_s = {row(params.q_start, 2)}$ to "
            f"$\\boldsymbol q_e = {row(params.q_end, 2)}$ {qu} along the {params.law} timing law\n\n"
            f"$$ \\boldsymbol q(s) = \\boldsymbol q_s + (\\boldsymbol q_e - \\boldsymbol q_s)\\,({_law_text(params.law).replace('*', ' ')}),"
            f"\\qquad s = t/T \\in [0, 1], $$\n\n"
            f"in the nominal duration $T = {params.T:g}$ s. Its model is $\\boldsymbol M(\\boldsymbol q)\\ddot{{\\boldsymbol q}} + "
            f"\\boldsymbol c(\\boldsymbol q, \\dot{{\\boldsymbol q}}) + \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau$: "
            f"$\\tau_i$ is the torque (force, for a prismatic joint) of motor $i$, positive in the direction of "
            f"increasing $q_i$. The joint torques (forces) are bounded: "
            f"$|\\tau_1(t)| \\le \\tau_{{\\max,1}} = {params.tau_max[0]:g}$ {u1} and "
            f"$|\\tau_2(t)| \\le \\tau_{{\\max,2}} = {params.tau_max[1]:g}$ {u2}, **for every** $t \\in [0, T]$ of the "
            f"motion (continuously, not only at samples; at $t = 0$ and $t = T$ the torque is that of the motion, the "
            f"limit from inside $[0, T]$). The motion is changed only by a uniform time scaling: the same path "
            f"$\\boldsymbol q(s)$ with $s = t/T'$ for another duration $T'$.\n\n"
            f"Asked (torques in {_vector_unit(params.kinds)}, times in s; give at least 4 significant digits):\n\n"
            f"1. The torque profile $\\boldsymbol\\tau(t)$ for the nominal $T$: give $\\boldsymbol\\tau(0)$, "
            f"$\\boldsymbol\\tau(T/4)$ and $\\boldsymbol\\tau(T/2)$.\n"
            f"2. The minimum duration $T^*$ of a uniform scaling at which every bound holds on all of $[0, T^*]$.\n"
            f"3. Which joint reaches its bound at $T^*$ (1 or 2), and at which instant $t^*$ of the scaled motion "
            f"(seconds from its start).\n"
            f"4. The torques $\\boldsymbol\\tau(t^*)$ of both joints there.\n")


def solution_text(params: Params, sol: Solution, checks=()) -> str:
    sc, T = sol.scaling, params.T
    i = sc.joint + 1
    a_star, g_star = (x[0] for x in ts.torque_terms(dynamics(params), params.path, [sc.s_star]))
    sign = "+" if a_star[sc.joint] > 0 else "-"
    lines = [
        r"**Scaling.** With $s = t/T$, $\dot{\boldsymbol q} = \boldsymbol q'(s)/T$ and $\ddot{\boldsymbol q} = "
        r"\boldsymbol q''(s)/T^2$; $\boldsymbol c$ is quadratic in $\dot{\boldsymbol q}$, so $\boldsymbol c(\boldsymbol q, "
        r"\boldsymbol q'/T) = \boldsymbol c(\boldsymbol q, \boldsymbol q')/T^2$ and"
        "\n\n$$ \\boldsymbol\\tau(s; T) = \\frac{\\boldsymbol M(\\boldsymbol q)\\boldsymbol q''(s) + \\boldsymbol c(\\boldsymbol q, "
        "\\boldsymbol q'(s))}{T^2} + \\boldsymbol g(\\boldsymbol q) = \\frac{\\boldsymbol a(s)}{T^2} + \\boldsymbol g(s). $$\n",
        f"**Nominal profile** ($T = {T:g}$ s): $\\boldsymbol a(0) = {row(sol.a[0])}$, $\\boldsymbol g(0) = {row(sol.g[0])}$, so "
        f"$\\boldsymbol\\tau(0) = {row(sol.tau_nominal[0])}$; $\\boldsymbol\\tau(T/4) = {row(sol.tau_nominal[1])}$ "
        f"($\\boldsymbol a(1/4) = {row(sol.a[1])}$, $\\boldsymbol g(1/4) = {row(sol.g[1])}$); "
        f"$\\boldsymbol\\tau(T/2) = {row(sol.tau_nominal[2])}$ ($\\boldsymbol a(1/2) = {row(sol.a[2])}$, "
        f"$\\boldsymbol g(1/2) = {row(sol.g[2])}$).\n",
        r"**Bound.** Since $|g_i(s)| < \tau_{\max,i}$ everywhere on the path, $|a_i/T^2 + g_i| \le \tau_{\max,i}$ holds iff "
        r"$T \ge T_i(s) = \sqrt{|a_i(s)| / (\tau_{\max,i} - \operatorname{sign}(a_i(s))\, g_i(s))}$, a condition monotone "
        r"in $T$: the feasible durations are $T \ge T^* = \max_i \max_s T_i(s)$. On a dense grid of $s$, refined by a "
        f"bounded scalar search: $\\max_s T_1(s) = {num(sc.T_joint[0])}$ s at $s = {num(sc.s_joint[0])}$, "
        f"$\\max_s T_2(s) = {num(sc.T_joint[1])}$ s at $s = {num(sc.s_joint[1])}$.\n",
        f"**Result.** $T^* = {num(sc.T_star)}$ s (a factor $T^*/T = {num(sc.T_star / T)}$); joint {i} binds at "
        f"$s^* = {num(sc.s_star)}$, i.e. $t^* = s^* T^* = {num(sc.t_star)}$ s, where $a_{i}(s^*) = {num(a_star[sc.joint])}$ and "
        f"$g_{i} = {num(g_star[sc.joint])}$, so $\\tau_{i}(t^*) = {sign}\\tau_{{\\max,{i}}}$: "
        f"$\\boldsymbol\\tau(t^*) = {row(sc.tau_star)}$.\n",
    ]
    if checks:
        lines.append(verified_list(checks, of="the closed form"))
    return "\n".join(lines)
