"""Family ex5: inverse dynamics by the recursive Newton-Euler algorithm (issue 17, item 1).

A draw is a serial robot of 2 or 3 joints, revolute (R) or prismatic (P), in standard DH with
alpha_i in {0, +pi/2, -pi/2} (planar when every alpha_i is 0 and every joint is revolute, else
spatial), its links bodies of revolution about their axes (the ex1 family's ``cylinder`` links:
``dynamics.robot``), under gravity g_0 along -z_0, -y_0 or -x_0, with numbers for every length,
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

from helpers.statements.serial_robot import ALPHA_TEXT, G0, dh_markdown, display_form, inertia_latex, latex_in
from helpers.statements.wording import num, plain_text, row, verified_list
from helpers.exercises.variant import Variant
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
G0 = G0                                # the symbol g0 (positive)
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
    """A draw: the joints (``dynamics.Joint``), gravity's direction, the numbers of the robot's symbols and the state."""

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
    def g_vector(self) -> np.ndarray:
        return self.g0 * np.array(GRAVITIES[self.gravity], dtype=float)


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
    """tau(q, qd, qdd) of a two-joint robot, each entry in ``dynamics.display_form`` (cached per robot)."""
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


def _unit(kind: str) -> str:
    return "N m" if kind == "R" else "N"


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
                                  sol.tau_symbolic[i], rng, unit=_unit(params.kinds[i]), variables=variables,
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
            number_answer(f"tau{i + 1}", rf"\tau_{{{i + 1}}}", res.tau[i], _unit(params.kinds[i]), RTOL, ATOL),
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
    res, n = sol.result, params.n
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
    return Variant(KEY, seed, variant_title(params), data(params), statement(params, solution),
                   solution_text(params, solution, checks), solution.answers, tuple(checks),
                   draw_figure=lambda fig: draw_figure(fig, params))


# ---------------------------------------------------------------------------------------------------
# Data, title, figure
# ---------------------------------------------------------------------------------------------------
def _gravity_text(gravity: str) -> str:
    return f"{gravity[0]}z_0" if gravity == "-z0" else f"{gravity[0]}{gravity[1]}_0"


def variant_title(params: Params) -> str:
    shape = "planar" if params.planar else "spatial"
    asked = ", symbolic tau" if params.n == 2 else ""
    return f"Newton-Euler: {shape} {params.kinds} arm, gravity {params.gravity}{asked}"


def figure_alt(params: Params) -> str:
    return (f"The {params.kinds} arm drawn in 3D at q = ({', '.join(f'{x:g}' for x in params.q)}), with the origins "
            f"O_0 to O_{params.n} of its DH frames joined by the links, each frame's axes x (red), y (green), z (blue), "
            f"and an arrow for gravity along {params.gravity}")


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
            "figure_alt": figure_alt(params)}


def draw_figure(fig, params: Params) -> None:
    """The arm at q with its DH frames (``ui.arm3d``) and a gravity arrow."""
    from helpers.ui.arm3d import draw_dh_arm, frames_function

    R = robot(params)
    lengths = [params.values[R.params.index(s)] for s in R.lengths]
    frames = frames_function(R.table, R.lengths)(params.q, lengths)
    ax = fig.add_subplot(projection="3d")
    first = params.joints[0]
    column = 0.3 if (first.kind == "R" and not first.a and not first.d) else 0.0
    arts = draw_dh_arm(ax, frames, axis_length=0.12, column=column)
    # the arm fills the picture: a cube around its joints (and the base column), not around its reach
    points = np.vstack([frames[:, :3, 3], [[0.0, 0.0, -column]]])
    centre = (points.max(axis=0) + points.min(axis=0)) / 2
    half = max(float(np.ptp(points, axis=0).max()) / 2 + 0.15, 0.3)
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        set_lim(c - half, c + half)
    g = np.array(GRAVITIES[params.gravity], dtype=float) * 0.5 * half
    start = centre + np.array([-0.75, -0.75, 0.75]) * half - 0.5 * g
    ax.quiver(*start, *g, color="#6c3483", lw=2, arrow_length_ratio=0.3)
    ax.text(*(start + g), r"$g_0$", color="#6c3483")
    ax.view_init(elev=20, azim=-60)
    fig.subplots_adjust(left=0.0, right=0.95, bottom=0.02, top=1.0)
    return arts


# ---------------------------------------------------------------------------------------------------
# Statement and solution
# ---------------------------------------------------------------------------------------------------
def _numbers_text(params: Params) -> str:
    R = robot(params)
    units = lambda s: "kg" if s.name.startswith("m") else ("kg m²" if s.name.startswith("I") else "m")  # noqa: E731
    return ", ".join(f"${sp.latex(s)} = {v:g}$ {units(s)}" for s, v in zip(R.params, params.values))


def _state_text(params: Params) -> str:
    unit = lambda kind, s: ("rad" if kind == "R" else "m") + s  # noqa: E731
    parts = []
    for name, vec, suffix in (("\\boldsymbol q", params.q, ""), ("\\dot{\\boldsymbol q}", params.qd, "/s"),
                              ("\\ddot{\\boldsymbol q}", params.qdd, "/s²")):
        units = ", ".join(unit(k, suffix) for k in params.kinds)
        parts.append(f"${name} = ({', '.join(f'{x:g}' for x in vec)})$ ({units})")
    return ", ".join(parts)


#: The links' inertial assumption as the statement words it: the distance d_ci is measured from the
#: point that each link's line names (``com_text``), not from "the joint".
CYLINDER = ("each link is a body of revolution about its axis ($x_i$ when $a_i \\neq 0$, otherwise $z_{i-1}$): its "
            "centre of mass $c_i$ lies on that axis at distance $d_{ci}$ from a point of the joint axis $z_{i-1}$, given "
            "for each link below (for a link along $z_{i-1}$: $O_{i-1}$ for a revolute one, $O_i$ for a prismatic one; "
            "for a link along $x_i$: the foot $O_i - a_i\\boldsymbol x_i$ of the common normal), and its principal "
            "axes of inertia are along frame $i$, two of the moments being equal")


def com_text(i: int, joint: Joint, row, q) -> str:
    """Where link i's centre of mass is, as a point of the frames (``serial_chain.link_inertia``'s cylinder
    case, ^ir_ci read back): ``c_i = P + d_ci u`` with P the origin d_ci is measured from and u the axis."""
    x, z, dc = rf"\boldsymbol x_{{{i}}}", rf"\boldsymbol z_{{{i - 1}}}", rf"d_{{c{i}}}"
    if joint.a:                       # ^ir_ci = (d_ci - a_i, 0, 0): from the foot of a_i on z_{i-1}, along x_i
        foot = f"O_{{{i - 1}}}" if row.d == 0 else f"O_{{{i - 1}}} + {latex_in(row.d, q)}\\,{z}"
        return f"c_{{{i}}} = {foot} + {dc}\\,{x}"
    if joint.kind == "R" and joint.d:  # ^ir_ci = (d_ci - d_i) ^iz_{i-1}: from O_{i-1}, towards O_i
        return f"c_{{{i}}} = O_{{{i - 1}}} + {dc}\\,{z}"
    origin = f"O_{{{i - 1}}}" if joint.kind == "R" else f"O_{{{i}}}"   # ^ir_ci = -d_ci ^iz_{i-1} (O_{i-1} = O_i for R)
    return f"c_{{{i}}} = {origin} - {dc}\\,{z}"


def statement(params: Params, sol: Solution) -> str:
    R, n = robot(params), params.n
    q = R.table.q
    links = "\n".join(rf"- link {i}: mass $m_{{{i}}}$, ${{}}^{{{i}}}\boldsymbol r_{{c{i}}} = {latex_in(L.r_c, q)}$ "
                      rf"(${com_text(i, j, row, q)}$), ${{}}^{{{i}}}\boldsymbol I_{{c{i}}} = {inertia_latex(L.I_c, q)}$"
                      for i, (L, j, row) in enumerate(zip(R.links, params.joints, R.table.rows), start=1))
    g = _gravity_text(params.gravity)
    items = []
    if n == 2:
        items.append(r"Give the joint torques (forces, for a prismatic joint) $\tau_1$ and $\tau_2$ as functions of "
                     r"$\boldsymbol q$, $\dot{\boldsymbol q}$, $\ddot{\boldsymbol q}$, the symbols of the table and of the "
                     r"links, and $g_0$ (symbolic).")
    items += [rf"At the given state, give the forward recursion's ${{}}^{{{n}}}\boldsymbol\omega_{{{n}}}$, "
              rf"${{}}^{{{n}}}\dot{{\boldsymbol\omega}}_{{{n}}}$ and ${{}}^{{{n}}}\boldsymbol a_{{c{n}}}$ of the last link.",
              r"At the same state, give the backward recursion's ${}^i\boldsymbol f_i$ and ${}^i\boldsymbol n_i$ for "
              + ", ".join(f"$i = {i}$" for i in range(n, 0, -1)) + ".",
              r"Give $\tau_i$ of every joint at that state."]
    asked = "\n".join(f"{k}. {item}" for k, item in enumerate(items, start=1))
    shape = "planar" if params.planar else "spatial"
    return (f"The {n}-joint {shape} robot ({params.kinds}) of the figure has the Denavit-Hartenberg table (standard "
            f"convention, joint variables $q_i$):\n\n{dh_markdown(R)}\n\n"
            f"Inertial data, in frame $i$: {CYLINDER}.\n\n{links}\n\n"
            f"Gravity acts along ${g}$: $\\boldsymbol g_0 = g_0\\,{row(GRAVITIES[params.gravity], 0)}^T$ in frame 0, "
            f"$g_0 = {params.g0:g}$ m/s². The numbers: {_numbers_text(params)}. The state: {_state_text(params)}.\n\n"
            f"Use the recursive Newton-Euler algorithm with the base at rest and gravity as an acceleration of the base, "
            f"${{}}^0\\boldsymbol\\omega_0 = {{}}^0\\dot{{\\boldsymbol\\omega}}_0 = \\boldsymbol 0$, "
            f"${{}}^0\\boldsymbol a_0 = -\\boldsymbol g_0$ (so that ${{}}^i\\boldsymbol a_{{ci}}$ is the acceleration of the centre "
            f"of mass minus $\\boldsymbol g_0$), and no load on the end effector. Every vector of link $i$ is expressed "
            f"in frame $i$; ${{}}^i\\boldsymbol f_i$ and ${{}}^i\\boldsymbol n_i$ are the force and the moment about $O_{{i-1}}$ "
            f"that link $i-1$ exerts on link $i$. Friction and the inertias of the motors are neglected, so $\\tau_i$ is "
            f"the projection on the joint axis $z_{{i-1}}$ of what link $i-1$ exerts on link $i$: "
            f"$\\tau_i = {{}}^i\\boldsymbol n_i^T\\,{{}}^i\\boldsymbol z_{{i-1}}$ for a revolute joint, "
            f"$\\tau_i = {{}}^i\\boldsymbol f_i^T\\,{{}}^i\\boldsymbol z_{{i-1}}$ for a prismatic one. "
            f"Give numbers to at least 4 significant digits, in SI units.\n\n"
            f"Asked:\n\n{asked}\n")


def _vec(v) -> str:
    return row(v, 4)


def solution_text(params: Params, sol: Solution, checks=()) -> str:
    n, res = params.n, sol.result
    R = robot(params)
    q = R.table.q
    out = [r"**The recursions** (``robots.newton_euler``; $\sigma_i = 1$ for a prismatic joint, "
           r"${}^i\boldsymbol z_{i-1} = {}^{i-1}R_i^T\boldsymbol z$, ${}^i\boldsymbol r_{i-1,i} = (a_i, d_i\sin\alpha_i, d_i\cos\alpha_i)$):"
           "\n\n$$ {}^i\\boldsymbol\\omega_i = {}^{i-1}R_i^T({}^{i-1}\\boldsymbol\\omega_{i-1} + (1-\\sigma_i)\\dot q_i\\boldsymbol z),\\quad "
           "{}^i\\dot{\\boldsymbol\\omega}_i = {}^{i-1}R_i^T({}^{i-1}\\dot{\\boldsymbol\\omega}_{i-1} + (1-\\sigma_i)(\\ddot q_i\\boldsymbol z + "
           "\\dot q_i\\,{}^{i-1}\\boldsymbol\\omega_{i-1}\\times\\boldsymbol z)) $$\n\n"
           "$$ {}^i\\boldsymbol a_i = {}^{i-1}R_i^T({}^{i-1}\\boldsymbol a_{i-1} + \\sigma_i\\ddot q_i\\boldsymbol z) + "
           "2\\sigma_i\\dot q_i\\,{}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol z_{i-1} + {}^i\\dot{\\boldsymbol\\omega}_i\\times{}^i\\boldsymbol r_{i-1,i} + "
           "{}^i\\boldsymbol\\omega_i\\times({}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol r_{i-1,i}),\\quad "
           "{}^i\\boldsymbol a_{ci} = {}^i\\boldsymbol a_i + {}^i\\dot{\\boldsymbol\\omega}_i\\times{}^i\\boldsymbol r_{ci} + "
           "{}^i\\boldsymbol\\omega_i\\times({}^i\\boldsymbol\\omega_i\\times{}^i\\boldsymbol r_{ci}) $$\n\n"
           "$$ {}^i\\boldsymbol f_i = {}^iR_{i+1}{}^{i+1}\\boldsymbol f_{i+1} + m_i\\,{}^i\\boldsymbol a_{ci},\\quad "
           "{}^i\\boldsymbol n_i = {}^iR_{i+1}{}^{i+1}\\boldsymbol n_{i+1} + ({}^i\\boldsymbol r_{i-1,i} + {}^i\\boldsymbol r_{ci})\\times{}^i\\boldsymbol f_i "
           "- {}^i\\boldsymbol r_{ci}\\times{}^iR_{i+1}{}^{i+1}\\boldsymbol f_{i+1} + {}^i\\boldsymbol I_{ci}{}^i\\dot{\\boldsymbol\\omega}_i + "
           "{}^i\\boldsymbol\\omega_i\\times({}^i\\boldsymbol I_{ci}{}^i\\boldsymbol\\omega_i) $$\n\n"
           "$$ \\tau_i = {}^i\\boldsymbol n_i^T\\,{}^i\\boldsymbol z_{i-1}\\ \\text{(revolute)},\\qquad "
           "\\tau_i = {}^i\\boldsymbol f_i^T\\,{}^i\\boldsymbol z_{i-1}\\ \\text{(prismatic)} $$\n",
           "with ${}^0\\boldsymbol\\omega_0 = {}^0\\dot{\\boldsymbol\\omega}_0 = \\boldsymbol 0$, ${}^0\\boldsymbol a_0 = -\\boldsymbol g_0 = "
           f"{_vec(-params.g_vector)}$ and ${{}}^{{{n + 1}}}\\boldsymbol f_{{{n + 1}}} = {{}}^{{{n + 1}}}\\boldsymbol n_{{{n + 1}}} = \\boldsymbol 0$.\n"]
    if sol.tau_symbolic is not None:
        taus = "\n".join(f"$$ \\tau_{{{i + 1}}} = {latex_in(sol.tau_symbolic[i], q)} $$" for i in range(n))
        out.append("**Symbolic torques.** Running the recursion on symbols and collecting:\n\n" + taus + "\n")
    lines = []
    for i in range(n):
        k = i + 1
        lines.append(f"- link {k}: ${{}}^{{{k}}}\\boldsymbol\\omega_{{{k}}} = {_vec(res.omega[i])}$, "
                     f"${{}}^{{{k}}}\\dot{{\\boldsymbol\\omega}}_{{{k}}} = {_vec(res.omega_dot[i])}$, "
                     f"${{}}^{{{k}}}\\boldsymbol a_{{{k}}} = {_vec(res.a[i])}$, ${{}}^{{{k}}}\\boldsymbol a_{{c{k}}} = {_vec(res.a_c[i])}$")
    out.append("**Forward recursion at the state** (rad/s, rad/s², m/s²):\n\n" + "\n".join(lines) + "\n")
    lines = [f"- link {i + 1}: ${{}}^{{{i + 1}}}\\boldsymbol f_{{{i + 1}}} = {_vec(res.f[i])}$ N, "
             f"${{}}^{{{i + 1}}}\\boldsymbol n_{{{i + 1}}} = {_vec(res.n[i])}$ N m" for i in reversed(range(n))]
    out.append("**Backward recursion:**\n\n" + "\n".join(lines) + "\n")
    out.append("**Joint torques:** " + ", ".join(f"$\\tau_{{{i + 1}}} = {num(res.tau[i])}$ {_unit(params.kinds[i])}"
                                                 for i in range(n)) + ".\n")
    if checks:
        out.append(verified_list(checks, of="the recursion"))
    return "\n".join(out)
