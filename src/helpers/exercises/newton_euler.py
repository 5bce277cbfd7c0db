"""Family ex5: inverse dynamics by the recursive Newton-Euler algorithm (issue 17, item 1).

A draw is a serial robot of 2 or 3 joints, revolute (R) or prismatic (P), in standard DH with
alpha_i in {0, +pi/2, -pi/2} (planar when every alpha_i is 0 and every joint is revolute, else
spatial), its links bodies of revolution about their axes (the ex1 family's ``cylinder`` links:
``robots.serial_chain.robot``), under gravity g_0 along -z_0, -y_0 or -x_0, with numbers for every length,
mass and inertia, and a state (q, qd, qdd).

Asked (``robots.newton_euler``, both recursions in its docstring):

- the forward recursion's ^nw_n, ^nwd_n and ^na_cn of the last link, at the state (numbers);
- the backward recursion's ^if_i and ^in_i of every link (the force and the moment about O_{i-1}
  that link i-1 exerts on link i, in frame i), at the state;
- tau_i at the state;
- for two joints, tau_1 and tau_2 symbolic, in q, qd, qdd, the symbols of the table and g0.

Typical mistakes (computed by the library's wrong recursions, ``newton_euler.MISTAKES``): gravity
left out or with its sign flipped, the Euler term wd x r or the centripetal w x (w x r) dropped, the
coupling terms qd_i w_{i-1} x z (and 2 qd_i w x z) dropped, the modified-DH (Craig) recursion on a
standard table, a vector given in frame i-1, the force of link i on link i-1.

Verified: tau against Pinocchio's ``rnea`` and against the Lagrange model M qdd + c + g
(``lagrange.RobotModel.from_dh``), the symbolic tau the same two ways at its sample points, and
every vector asked against Pinocchio's frame velocities, accelerations and joint forces
(``robots.pinocchio_recursion``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from helpers.exercises.variant import Variant, worded
from helpers.statements import newton_euler as words
from helpers.statements.newton_euler import joint_unit
from helpers.statements.serial_robot import ALPHA_TEXT, G0, display_form
from helpers.statements.wording import plain_text
from helpers.grading.answer import Answer, Check, expression_answer, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import velocity_symbols
from helpers.robots.newton_euler import NewtonEuler, NewtonEulerResult, acceleration_symbols, newton_euler_symbolic
from helpers.robots.pinocchio_model import PinocchioBuilder
from helpers.robots.pinocchio_recursion import rnea_vectors
from helpers.robots import serial_chain
from helpers.robots.serial_chain import Chain, Joint, Robot

KEY = "ex5"
TITLE = "Inverse dynamics by the recursive Newton-Euler algorithm"
G0_VALUE = 9.81
GRAVITIES = {"-z0": (0, 0, -1), "-y0": (0, -1, 0), "-x0": (-1, 0, 0)}
TOLERANCE = 1e-9                         # relative agreement with Pinocchio and with the Lagrange model
MAX_TAU_OPS = 220                        # a symbolic tau_i (2 joints) longer than this is not an exam answer
MIN_GRAVITY_EFFECT = 0.05                # |tau(g0) - tau(0)| at the state, N m or N: gravity must matter
MIN_VELOCITY_EFFECT = 0.05               # |tau(qd) - tau(0)| at the state: the Coriolis and centrifugal terms must matter
SAMPLE_SEED = 20240612
#: numbers: 4 significant digits (check.tolerance); a zero entry of a vector is 0 at the size of its
#: other entries (vector_answer's default zero tolerance)
RTOL, ATOL = 1e-3, None


@dataclass(frozen=True)
class Params:
    """A draw: the joints (``robots.serial_chain.Joint``), gravity's direction, the numbers of the robot's symbols and the state."""

    joints: tuple[Joint, ...]
    gravity: str
    values: tuple[float, ...]            # for robot(...).params, in that order
    q: tuple[float, ...]
    qd: tuple[float, ...]
    qdd: tuple[float, ...]
    g0: float = G0_VALUE

    def __post_init__(self):
        n = len(self.joints)
        if n not in (2, 3):
            raise ValueError(f"joints: this family has 2 or 3 joints, got {n}")
        if self.gravity not in GRAVITIES:
            raise ValueError(f"gravity must be one of {tuple(GRAVITIES)}, got {self.gravity!r}")
        for name in ("q", "qd", "qdd"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name} must have {n} entries, got {len(getattr(self, name))}")

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def kinds(self) -> str:
        return "".join(j.kind for j in self.joints)

    @property
    def planar(self) -> bool:
        return all(j.alpha == 0 and j.kind == "R" for j in self.joints)

    @property
    def chain(self) -> Chain:
        return Chain(self.joints, "cylinder")

    @property
    def g_direction(self) -> tuple[int, int, int]:
        """The unit vector of gravity in frame 0 (``GRAVITIES``)."""
        return GRAVITIES[self.gravity]

    @property
    def g_vector(self) -> np.ndarray:
        return self.g0 * np.array(self.g_direction, dtype=float)


def robot(params: Params) -> Robot:
    """The DH table and links of these joints, cylinder links (``serial_chain.robot``)."""
    return serial_chain.robot(params.chain)


@lru_cache(maxsize=64)
def numeric(joints: tuple[Joint, ...]) -> NewtonEuler:
    R = serial_chain.robot(Chain(joints, "cylinder"))
    return NewtonEuler(R.table, list(R.links), R.params)


# ---------------------------------------------------------------------------------------------------
# Drawing
# ---------------------------------------------------------------------------------------------------
def _r(x: float, digits: int = 2) -> float:
    return float(round(float(x), digits))


def _draw_joint(rng: np.random.Generator, first: bool) -> Joint:
    kind = "R" if rng.random() < (0.85 if first else 0.7) else "P"
    alpha = int(rng.choice([-1, 0, 1], p=[0.25, 0.5, 0.25]))
    a = bool(rng.random() < 0.6)
    if kind == "R":
        return Joint("R", alpha, a, bool(rng.random() < 0.3))
    return Joint("P", alpha, a, False, int(rng.integers(0, 2)))


def _values(R: Robot, rng: np.random.Generator) -> tuple[float, ...]:
    """Numbers for the robot's symbols: masses 1-5 kg, lengths 0.3-1 m, d_ci inside its link, rod-like inertias."""
    lengths = {s: _r(rng.uniform(0.3, 1.0)) for s in R.lengths}
    out = {}
    for s in R.params:
        name = s.name
        if s in lengths:
            out[s] = lengths[s]
        elif name.startswith("m"):
            out[s] = _r(rng.uniform(1.0, 5.0), 1)
    for i, L in enumerate(R.links, start=1):
        for s in sorted(L.r_c.free_symbols | L.I_c.free_symbols, key=lambda x: x.name):
            if s in out:
                continue
            if s.name.startswith("d_c"):
                own = [lengths[x] for x in (sp.Symbol(f"a{i}", positive=True), sp.Symbol(f"d{i}", positive=True)) if x in lengths]
                out[s] = _r(rng.uniform(0.3, 0.7) * (own[0] if own else 0.5))
    for i, L in enumerate(R.links, start=1):
        m = out[L.m]
        for s in sorted(L.I_c.free_symbols, key=lambda x: x.name):   # a rod of 0.5 m: about m l^2 / 12, and thin across
            out[s] = _r(m * rng.uniform(0.01, 0.05), 3)
    return tuple(out[s] for s in R.params)


def draw(rng: np.random.Generator) -> Params:
    n = int(rng.choice([2, 3], p=[0.6, 0.4]))
    joints = tuple(_draw_joint(rng, i == 0) for i in range(n))
    planar = all(j.alpha == 0 and j.kind == "R" for j in joints)
    gravity = "-y0" if planar else str(rng.choice(["-z0", "-z0", "-y0", "-x0"]))
    R = serial_chain.robot(Chain(joints, "cylinder"))
    values = _values(R, rng)
    q = tuple(_r(rng.uniform(-math.pi, math.pi)) if j.kind == "R" else _r(rng.uniform(0.2, 1.0)) for j in joints)
    qd = tuple(_r(rng.choice([-1, 1]) * rng.uniform(0.3, 2.0)) for _ in joints)
    qdd = tuple(_r(rng.choice([-1, 1]) * rng.uniform(0.3, 3.0)) for _ in joints)
    return Params(joints, gravity, values, q, qd, qdd)


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    result: NewtonEulerResult                   # at the state, numbers
    wrong: dict[str, NewtonEulerResult]         # the typical wrong recursions at the state
    R: list[np.ndarray]                         # ^{i-1}R_i at the state
    tau_symbolic: sp.Matrix | None              # two joints: tau(q, qd, qdd), display form
    tau_wrong: dict[str, sp.Matrix]             # two joints: the wrong recursions, symbolic
    answers: tuple[Answer, ...] = ()


@lru_cache(maxsize=64)
def symbolic(joints: tuple[Joint, ...], gravity: str, mistake: str | None = None) -> sp.Matrix:
    """tau(q, qd, qdd) of a two-joint robot, each entry in ``statements.serial_robot.display_form`` (cached per robot)."""
    R = serial_chain.robot(Chain(joints, "cylinder"))
    res = newton_euler_symbolic(R.table, list(R.links), G0 * sp.Matrix(GRAVITIES[gravity]), mistake=mistake)
    return res.tau.applyfunc(lambda e: display_form(e, R.table.q))


def _solve(params: Params) -> Solution:
    ne = numeric(params.joints)
    args = (params.q, params.qd, params.qdd, params.values, params.g_vector)
    result = _cleaned(ne(*args))
    wrong = {m: _cleaned(ne(*args, mistake=m)) for m in ("no_gravity", "gravity_sign", "no_euler", "no_centripetal",
                                                "no_coupling", "modified_dh")}
    R, _, _ = ne.geometry(params.q, params.values)
    tau_s, tau_w = None, {}
    if params.n == 2:
        tau_s = symbolic(params.joints, params.gravity)
        tau_w = {m: symbolic(params.joints, params.gravity, m) for m in ("no_gravity", "gravity_sign", "modified_dh")}
    return Solution(result, wrong, R, tau_s, tau_w)


def _cleaned(res: NewtonEulerResult) -> NewtonEulerResult:
    return NewtonEulerResult(*(tuple(_clean(v) for v in getattr(res, key)) for key in ("omega", "omega_dot", "a", "a_c", "f", "n")),
                             _clean(res.tau))


MESSAGES = {
    "no_gravity": "gravity is left out: the recursion starts from the base acceleration a_0 = -g_0, not 0",
    "gravity_sign": "gravity has the wrong sign: the base acceleration is a_0 = -g_0 (the base accelerates upwards), not +g_0",
    "no_euler": "the term of the angular acceleration, wd_i x r, is missing from the linear acceleration",
    "no_centripetal": "the centripetal term w_i x (w_i x r) is missing from the linear acceleration",
    "no_coupling": "a coupling term is missing: qd_i w_{i-1} x z in wd_i (revolute joints) or the Coriolis term "
                   "2 qd_i w_i x z_{i-1} in a_i (prismatic joints)",
    "modified_dh": "this is the modified-DH (Craig) recursion, with w_{i-1} and the offset in frame i-1: with a standard "
                   "DH table the offset r_{i-1,i} turns with joint i, so use w_i and r_{i-1,i} in frame i",
}


def _clean(x) -> np.ndarray:
    """Entries below 1e-12 (rounding noise of cos(pi/2)) to zero, and no -0.0."""
    x = np.asarray(x, dtype=float)
    return np.where(np.abs(x) < 1e-12, 0.0, x) + 0.0


def _answers(params: Params, sol: Solution) -> tuple[Answer, ...]:
    n, res, wrong, Rm = params.n, sol.result, sol.wrong, sol.R
    rng = np.random.default_rng(SAMPLE_SEED)
    out = []
    if sol.tau_symbolic is not None:
        R = robot(params)
        variables = sorted({*R.table.q, *velocity_symbols(R.table.q), *acceleration_symbols(R.table.q), *R.params, G0},
                           key=lambda s: s.name)
        for i in range(n):
            a = expression_answer(f"tau{i + 1}_expr", rf"\tau_{{{i + 1}}}(\boldsymbol q, \dot{{\boldsymbol q}}, \ddot{{\boldsymbol q}})",
                                  sol.tau_symbolic[i], rng, unit=joint_unit(params.kinds[i]), variables=variables,
                                  note="in the symbols of the table, qd_i and qdd_i for the joint velocities and accelerations, and g0")
            out.append(with_mistakes(a, *((m, MESSAGES[m], sol.tau_wrong[m][i]) for m in sol.tau_wrong)))
    last = n - 1
    in_prev = "this is the vector in frame {k} (rotated by R_{n}): every vector of link {n} is asked in frame {n}"
    out.append(with_mistakes(
        vector_answer(f"w{n}", rf"{{}}^{{{n}}}\boldsymbol\omega_{{{n}}}", res.omega[last], "rad/s", RTOL, ATOL),
        ("frame_prev", in_prev.format(k=n - 1, n=n), _clean(Rm[last] @ res.omega[last]))))
    out.append(with_mistakes(
        vector_answer(f"wd{n}", rf"{{}}^{{{n}}}\dot{{\boldsymbol\omega}}_{{{n}}}", res.omega_dot[last], "rad/s^2", RTOL, ATOL),
        ("no_coupling", MESSAGES["no_coupling"], wrong["no_coupling"].omega_dot[last]),
        ("frame_prev", in_prev.format(k=n - 1, n=n), _clean(Rm[last] @ res.omega_dot[last]))))
    out.append(with_mistakes(
        vector_answer(f"ac{n}", rf"{{}}^{{{n}}}\boldsymbol a_{{c{n}}}", res.a_c[last], "m/s^2", RTOL, ATOL,
                      note="the acceleration of the centre of mass minus g_0, as the recursion gives it"),
        *((m, MESSAGES[m], wrong[m].a_c[last]) for m in ("no_gravity", "gravity_sign", "no_euler", "no_centripetal",
                                                         "no_coupling", "modified_dh")),
        ("frame_prev", in_prev.format(k=n - 1, n=n), _clean(Rm[last] @ res.a_c[last]))))
    for i in reversed(range(n)):
        k = i + 1
        frame = f"this is the vector in frame {k - 1} (rotated by R_{k}): f_{k} and n_{k} are asked in frame {k}"
        for name, symbol, vec, unit in (("f", "f", res.f, "N"), ("n", "n", res.n, "N m")):
            label = rf"{{}}^{{{k}}}\boldsymbol {symbol}_{{{k}}}"
            out.append(with_mistakes(
                vector_answer(f"{name}{k}", label, vec[i], unit, RTOL, ATOL),
                ("reaction", f"the sign is flipped: this is what link {k} exerts on link {k - 1}; the asked "
                             f"{'force' if name == 'f' else 'moment'} is the one link {k - 1} exerts on link {k}", _clean(-vec[i])),
                ("frame_prev", frame, _clean(Rm[i] @ vec[i])),
                *((m, MESSAGES[m], getattr(wrong[m], name)[i]) for m in ("no_gravity", "gravity_sign", "modified_dh"))))
    for i in range(n):
        out.append(with_mistakes(
            number_answer(f"tau{i + 1}", rf"\tau_{{{i + 1}}}", res.tau[i], joint_unit(params.kinds[i]), RTOL, ATOL),
            *((m, MESSAGES[m], wrong[m].tau[i]) for m in ("no_gravity", "gravity_sign", "no_euler", "no_centripetal",
                                                         "no_coupling", "modified_dh")),
            ("sign", "the sign is flipped: tau_i is the projection of n_i (or f_i) on z_{i-1}, the action of link i-1 on link i",
             _clean(-res.tau[i]))))
    return tuple(out)


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
@lru_cache(maxsize=64)
def lagrange_model(joints: tuple[Joint, ...], gravity: str) -> RobotModel:
    R = serial_chain.robot(Chain(joints, "cylinder"))
    return RobotModel.from_dh(R.table, list(R.links), G0 * sp.Matrix(GRAVITIES[gravity]), params=list(R.params) + [G0])


def verify(params: Params, sol: Solution) -> list[Check]:
    R = robot(params)
    builder = PinocchioBuilder(R.table, list(R.links), R.params)
    model = lagrange_model(params.joints, params.gravity)
    res = sol.result
    ref = rnea_vectors(builder, params.values, params.q, params.qd, params.qdd, params.g_vector)
    scale = max(1.0, float(np.abs(ref["tau"]).max()))
    err_pin = float(np.abs(res.tau - ref["tau"]).max()) / scale
    v = {**dict(zip(R.params, params.values)), G0: params.g0}
    lagrange = model.M_num(params.q, v) @ np.array(params.qdd) + model.c_num(params.q, params.qd, v) + model.g_num(params.q, v)
    err_lag = float(np.abs(res.tau - lagrange).max()) / scale
    checks = [Check("tau vs Pinocchio rnea", bool(err_pin <= TOLERANCE),
                    f"max |tau - tau_rnea| / max(1, |tau|) = {err_pin:.1e} at the state (bound {TOLERANCE:g})", err_pin, TOLERANCE),
              Check("tau vs Lagrange M qdd + c + g", bool(err_lag <= TOLERANCE),
                    f"max |tau - (M qdd + c + g)| / max(1, |tau|) = {err_lag:.1e}, M, c, g from the DH table by moving "
                    f"frames and Christoffel symbols (bound {TOLERANCE:g})", err_lag, TOLERANCE)]
    worst, where = 0.0, ""
    for key in ("omega", "omega_dot", "a_c", "f", "n"):
        mine, theirs = np.array(getattr(res, key)), np.array(ref[key])
        err = float(np.abs(mine - theirs).max()) / max(1.0, float(np.abs(theirs).max()))
        if err > worst or not where:
            worst, where = err, key
    checks.append(Check("recursion vectors vs Pinocchio", bool(worst <= TOLERANCE),
                        f"w_i, wd_i, a_ci, f_i, n_i of every link against Pinocchio's frame velocities, spatial accelerations "
                        f"and joint forces: max relative error {worst:.1e} (at {where}; bound {TOLERANCE:g})", worst, TOLERANCE))
    if sol.tau_symbolic is not None:
        worst_pin = worst_lag = 0.0
        q_s, qd_s, qdd_s = R.table.q, velocity_symbols(R.table.q), acceleration_symbols(R.table.q)
        for a in sol.answers:
            if a.kind != "expression":
                continue
            i = int(a.name[3]) - 1
            for point, value in zip(a.points, a.values):
                values = [point[s.name] for s in R.params]
                g = point[G0.name] * np.array(GRAVITIES[params.gravity], dtype=float)
                q, qd, qdd = ([point[s.name] for s in syms] for syms in (q_s, qd_s, qdd_s))
                expected = rnea_vectors(builder, values, q, qd, qdd, g, physical=False)["tau"][i]
                pv = {**dict(zip(R.params, values)), G0: point[G0.name]}
                lag = (model.M_num(q, pv) @ np.array(qdd) + model.c_num(q, qd, pv) + model.g_num(q, pv))[i]
                worst_pin = max(worst_pin, float(abs(value - expected)) / max(1.0, abs(expected)))
                worst_lag = max(worst_lag, float(abs(value - lag)) / max(1.0, abs(lag)))
        checks.append(Check("symbolic tau vs Pinocchio and Lagrange at its sample points",
                            bool(max(worst_pin, worst_lag) <= TOLERANCE),
                            f"2 expressions x 5 points: max relative error {worst_pin:.1e} against rnea, {worst_lag:.1e} "
                            f"against M qdd + c + g (bound {TOLERANCE:g})", max(worst_pin, worst_lag), TOLERANCE))
    return checks


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
def reject(params: Params) -> str | None:
    reason = serial_chain.structural_reason(params.chain)
    if reason:
        return reason
    ne = numeric(params.joints)
    args = (params.q, params.qd, params.qdd, params.values)
    effect = float(np.abs(ne.tau(*args, params.g_vector) - ne.tau(*args, (0.0, 0.0, 0.0))).max())
    if effect < MIN_GRAVITY_EFFECT:
        return f"gravity along {params.gravity} hardly acts at this state (|tau_g| = {effect:.2g})"
    effect = float(np.abs(ne.tau(*args, params.g_vector) - ne.tau(params.q, np.zeros(params.n), params.qdd, params.values,
                                                                  params.g_vector)).max())
    if effect < MIN_VELOCITY_EFFECT:
        return f"no Coriolis or centrifugal torque at this state (|tau(qd) - tau(0)| = {effect:.2g}): the links move on the axes"
    if params.n == 2:
        ops = max(sp.count_ops(e) for e in symbolic(params.joints, params.gravity))
        if ops > MAX_TAU_OPS:
            return f"a symbolic tau_i has {ops} operations (at most {MAX_TAU_OPS})"
    return None


def solve(params: Params) -> Solution:
    sol = _solve(params)
    sol.answers = _answers(params, sol)
    return sol


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params), solution.answers)


# ---------------------------------------------------------------------------------------------------
# Data (the words: helpers.statements.newton_euler)
# ---------------------------------------------------------------------------------------------------
def data(params: Params) -> dict:
    R = robot(params)
    rows = [{"alpha": ALPHA_TEXT[j.alpha], "a": plain_text(r.a), "d": plain_text(r.d), "theta": plain_text(r.theta), "joint": r.joint}
            for r, j in zip(R.table.rows, params.joints)]
    links = [{"m": plain_text(L.m), "r_c": [plain_text(x) for x in L.r_c], "I_c": [[plain_text(x) for x in r] for r in L.I_c.tolist()]}
             for L in R.links]
    return {"n": params.n, "joints": params.kinds, "dh": rows, "links": links,
            "values": {s.name: v for s, v in zip(R.params, params.values)},
            "gravity": {"direction": params.gravity, "g0": params.g0, "vector": [float(x) for x in params.g_vector]},
            "q": list(params.q), "qd": list(params.qd), "qdd": list(params.qdd),
            "recursion": {"base": "w0 = wd0 = 0, a0 = -g0", "end_effector_load": "none",
                          "f_i, n_i": "force and moment about O_{i-1} of link i-1 on link i, in frame i"},
            "asked": (["tau symbolic"] if params.n == 2 else []) + [f"w{params.n}", f"wd{params.n}", f"ac{params.n}"]
            + [f"{x}{i}" for i in range(params.n, 0, -1) for x in "fn"] + ["tau"],
            "figure_alt": words.figure_alt(params)}
