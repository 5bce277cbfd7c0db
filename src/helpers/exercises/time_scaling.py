"""Family ex6: uniform time scaling of a rest-to-rest trajectory under joint torque bounds.

A draw is a 2-DOF robot of a plane, RR or RP (the DH tables and links of ``robots.planar_pair``:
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
from helpers.exercises.variant import Variant, worded
from helpers.statements import time_scaling as words
from helpers.statements.time_scaling import law_text, units_of, vector_unit
from helpers.statements.wording import plain_text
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
    a_star: np.ndarray                            # a(s*) at the binding instant s* (scaling.s_star)
    g_star: np.ndarray                            # g(s*)


SAMPLES = (0.0, 0.25, 0.5)


@lru_cache(maxsize=64)
def solve(params: Params) -> Solution:
    dyn, path = dynamics(params), params.path
    scaling = ts.minimum_duration(dyn, path, params.tau_max)
    a, g = ts.torque_terms(dyn, path, SAMPLES)
    tau = ts.scaled_torque(a, g, params.T)
    s = np.linspace(0.0, 1.0, ts.GRID)
    bounds = ts.duration_bounds(*ts.torque_terms(dyn, path, s), params.tau_max)
    a_star, g_star = (x[0] for x in ts.torque_terms(dyn, path, [scaling.s_star]))
    as_tuples = lambda x: tuple(tuple(float(v) for v in r) for r in x)  # noqa: E731
    return Solution(scaling, as_tuples(tau), as_tuples(a), as_tuples(g), bounds, a_star, g_star)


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
    T, unit = params.T, vector_unit(params.kinds)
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
    a_star, g_star = sol.a_star, sol.g_star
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
    return worded(KEY, seed, words, params, solution, checks, data(params), _answers(params, solution))


# ---------------------------------------------------------------------------------------------------
# Data (the words: helpers.statements.time_scaling)
# ---------------------------------------------------------------------------------------------------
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
            "trajectory": {"law": params.law, "p(s)": law_text(params.law),
                           "q_start": list(params.q_start), "q_end": list(params.q_end), "T": params.T,
                           "rest_to_rest": True, "scaling": "uniform: q(t) = q(s), s = t/T"},
            "tau_max": list(params.tau_max), "tau_units": list(units),
            "convention": "|tau_i(t)| <= tau_max_i for every t in [0, T] (continuous time, ends included)",
            "figure_alt": words.figure_alt(params)}


