"""Family ex1: the dynamic model of a serial robot by moving frames, as in Exercise 1 of June 2024.

A draw is a serial robot with 2-4 joints, revolute (R) or prismatic (P), in standard DH:

    alpha_i in {0, +pi/2, -pi/2};  a_i, d_i either 0 or a symbol (d_i = q_i for a prismatic joint,
    whose theta_i is 0 or pi/2),

with link inertias under one of three assumptions, in frame i:

    cylinder   (the exam's): the CoM on the link's axis, the inertia symmetric about that axis.
               The axis of link i is x_i when a_i != 0, else z_{i-1}; with u = ^i z_{i-1} =
               (0, sin alpha_i, cos alpha_i):
                   a_i != 0:              ^ir_ci = (d_ci - a_i, 0, 0)     (CoM at d_ci from O_{i-1} along x_i)
                   a_i = 0, R, d_i != 0:  ^ir_ci = (d_ci - d_i) u          (at d_ci from O_{i-1} along z_{i-1})
                   otherwise:             ^ir_ci = -d_ci u                 (at d_ci behind O_i on z_{i-1})
               ^iI_ci = diag with I_ci<axis> about the axis and I_ci<t> across it (t = z for
               axis x, else x), as the exam writes diag(I_c1x, I_c1y, I_c1x) and diag(I_c2x, I_c2z, I_c2z);
    principal: the same CoM, ^iI_ci = diag(I_cix, I_ciy, I_ciz) (principal axes along frame i);
    generic:   ^ir_ci = (r_cix, r_ciy, r_ciz) and a full symmetric ^iI_ci (two-joint robots only).

Asked: T_i of each link (when short enough to write) and the components of ^nw_n and ^nv_cn (the
moving-frames recursion of ``moving_frames``), the entries of M(q), the number of coefficients of a
minimal parametrization M(q) qdd = Y(q, qdd) rho (``parametrization``), and for some variants c(q, qd)
from the Christoffel symbols and g(q) for gravity along -z_0 (``lagrange``).

Verified independently with Pinocchio (``pinocchio_model``): M and every answered expression at its
sample points (CRBA, RNEA, generalized gravity, body velocities and energies), Y rho against the
CRBA's M qdd, the rank certificate of Y, and the coefficient count from Pinocchio models alone.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin
import sympy as sp

from helpers.exercises.variant import Variant, worded
from helpers.statements import dynamics as words
from helpers.statements.serial_robot import ALPHA_TEXT, G0, display_form, monomials, short_form
from helpers.statements.wording import plain_text
from helpers.grading.answer import Answer, Check, expression_answer, number_answer, worst_at_points
from helpers.grading.mistakes import with_mistakes
from helpers.robots.known_parameters import count_with_known
from helpers.robots.lagrange import coriolis_vector, gravity_vector, potential_energy_dh
from helpers.robots.moving_frames import LinkStep, inertia_from_steps, moving_frames, velocity_symbols
from helpers.robots.parametrization import LinearParametrization, minimal_parametrization, rank_certificate
from helpers.robots.serial_chain import ALPHA, INERTIAS, Joint, Robot, robot, structural_reason
from helpers.robots.pinocchio_model import PinocchioBuilder, coefficient_count, crba_M, link_velocities

KEY = "ex1"
TITLE = "Dynamic model of a serial robot by moving frames"

# Size bounds of an exam exercise (reject the draw beyond them)
MAX_COEFFICIENTS = 12            # a minimal parametrization with at most this many rho
MAX_RHO_TERMS = 8                # rho-terms of one entry of M in the rho form
MAX_ENTRY_OPS = 260              # count_ops of one entry of M, sum_l rho_l G_l[i, k], before shortening G
MAX_C_TERMS = 12                 # c is asked (when drawn) if each c_i has at most this many terms
MAX_T_OPS = 250                  # T_i is asked when its expanded form is at most this long
MIN_EIGENVALUE_RATIO = 1e-6      # M must be positive definite: min/max eigenvalue at random points
TOLERANCE = 1e-9                 # relative agreement with Pinocchio
SAMPLE_SEED = 20240612           # the sample points of the expression answers (any fixed seed)


@dataclass(frozen=True)
class Params:
    """A draw of the family: the DH rows, the inertia assumption, and what is asked beyond M and rho."""

    joints: tuple[Joint, ...]
    inertia: str = "cylinder"
    gravity: bool = False            # ask g(q), gravity -g0 along z_0
    ask_c: bool = False              # ask c(q, qd), if short enough (``MAX_C_TERMS``)

    def __post_init__(self):
        if not 2 <= len(self.joints) <= 4:
            raise ValueError(f"a robot of this family has 2-4 joints, got {len(self.joints)}")
        if self.inertia not in INERTIAS:
            raise ValueError(f"inertia must be one of {INERTIAS}, got {self.inertia!r}")

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def kinds(self) -> str:
        return "".join(j.kind for j in self.joints)


# ---------------------------------------------------------------------------------------------------
# The derivation (library calls only), shared by reject and solve
# ---------------------------------------------------------------------------------------------------


@dataclass
class Core:
    """The derivation up to the parametrization: enough to judge the size of the exercise."""

    robot: Robot
    q: tuple
    qd: tuple
    steps: list[LinkStep]
    M: sp.Matrix                     # from the moving-frames recursion (expanded)
    par: LinearParametrization
    G: dict                          # {(l, i, k): G_l[i, k](q)}, M = sum_l rho_l G_l, G_l = d Y_l / d qdd
    sizes: dict


@lru_cache(maxsize=256)
def core(params: Params) -> Core:
    """Moving frames -> M(q) -> minimal parametrization, and the sizes of what would be asked."""
    R = robot(params)
    q = R.table.q
    qd = velocity_symbols(q)
    steps = moving_frames(R.table, list(R.links), qd)
    M = inertia_from_steps(steps, list(R.links), qd)
    par = minimal_parametrization(M, q, R.params)
    n, r = len(q), par.n_coefficients
    G = {}
    for l in range(r):
        for i in range(n):
            for k in range(i, n):
                entry = sp.expand(sp.diff(par.Y[i, l], par.qdd[k]))
                if entry != 0:
                    G[(l, i, k)] = entry
    terms = [sum((l, i, k) in G for l in range(r)) for i in range(n) for k in range(i, n)]
    ops = [sum(sp.count_ops(G[(l, i, k)]) + sp.count_ops(par.rho[l]) + 1 for l in range(r) if (l, i, k) in G)
           for i in range(n) for k in range(i, n)]
    sizes = {"coefficients": r, "rho_terms": max(terms), "entry_ops": max(ops)}
    return Core(R, q, qd, steps, M, par, G, sizes)


@dataclass
class Solution:
    core: Core
    rho: tuple[sp.Symbol, ...]       # rho_1 ... rho_r, names for the coefficients core.par.rho
    M_rho: sp.Matrix                 # M = sum_l rho_l G_l(q), each G_l[i, k] shortened for display
    c_rho: sp.Matrix | None          # c(q, qd) from the Christoffel symbols of M_rho
    g: sp.Matrix | None
    answers: tuple[Answer, ...] = ()
    asked_T: tuple[int, ...] = ()    # links whose T_i is asked

    def __getattr__(self, name):     # robot, q, qd, steps, M, par, sizes: those of the core
        if name == "core":
            raise AttributeError(name)
        return getattr(self.core, name)

    @property
    def rho_values(self) -> dict:
        return dict(zip(self.rho, self.core.par.rho))

    def in_parameters(self, expr):
        """An expression of the rho form written in the link parameters (no expansion)."""
        return sp.sympify(expr).xreplace(self.rho_values)


@lru_cache(maxsize=64)
def derive(params: Params) -> Solution:
    """The core, then M in rho (shortened), c from the Christoffel symbols, g from U."""
    C = core(params)
    q, qd, n = C.q, C.qd, len(C.q)
    rho = sp.symbols(f"rho1:{C.par.n_coefficients + 1}", real=True)
    M_rho = sp.zeros(n, n)
    for (l, i, k), entry in C.G.items():
        M_rho[i, k] += rho[l] * short_form(entry)
        if k != i:
            M_rho[k, i] = M_rho[i, k]
    c_rho = coriolis_vector(M_rho, q, qd) if params.ask_c else None
    if c_rho is not None and max(len(monomials(c, q)) for c in c_rho) > MAX_C_TERMS:
        c_rho = None  # too long to ask in an exam: this variant asks M (and g) only
    g = None
    if params.gravity:
        g = gravity_vector(potential_energy_dh(C.robot.table, list(C.robot.links), sp.Matrix([0, 0, -G0])), q)
    return Solution(C, rho, M_rho, c_rho, g)


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
#: Probability that a_i (and d_i, revolute joints) is a symbol, by number of joints: fewer on longer
#: chains, whose expressions would otherwise often exceed the size bounds (a rejected draw costs time).
P_LENGTH = {2: (0.6, 0.35), 3: (0.55, 0.3), 4: (0.35, 0.15)}


def _draw_joint(rng: np.random.Generator, first: bool, n: int) -> Joint:
    kind = "R" if rng.random() < (0.85 if first else 0.7) else "P"
    alpha = int(rng.choice([-1, 0, 1], p=[0.3, 0.35, 0.35]))
    p_a, p_d = P_LENGTH[n]
    a = bool(rng.random() < p_a)
    if kind == "R":
        return Joint("R", alpha, a, bool(rng.random() < p_d))
    return Joint("P", alpha, a, False, int(rng.integers(0, 2)))


def _positive_definite_ratio(R: Robot, rng: np.random.Generator) -> float:
    builder = PinocchioBuilder(R.table, list(R.links), R.params)
    worst = math.inf
    for _ in range(3):
        values = _parameter_values(R.params, rng)
        model = builder.model(values, physical=False)  # the numbers the checks below use
        M = crba_M(model, rng.uniform(-math.pi, math.pi, R.table.n))
        eig = np.linalg.eigvalsh(M)
        worst = min(worst, eig[0] / eig[-1])
    return worst


def _parameter_values(symbols, rng: np.random.Generator) -> list[float]:
    """Random values: positive parameters in [0.5, 2], signed ones (products of inertia, CoM offsets) in [-0.3, 0.3]."""
    return [float(rng.uniform(0.5, 2.0)) if s.is_positive else float(rng.uniform(-0.3, 0.3)) for s in symbols]


def draw(rng: np.random.Generator) -> Params:
    n = int(rng.choice([2, 3, 3, 4]))
    joints = tuple(_draw_joint(rng, i == 0, n) for i in range(n))
    inertia = str(rng.choice(["cylinder", "principal", "generic"], p=[0.6, 0.3, 0.1]))
    if inertia == "generic" and n > 2:
        inertia = "cylinder"
    gravity = bool(rng.random() < 0.5)
    ask_c = bool(n <= 3 and rng.random() < 0.5)
    return Params(joints, inertia, gravity, ask_c)


def reject(params: Params) -> str | None:
    reason = structural_reason(params)
    if reason:
        return reason
    sol = core(params)
    s = sol.sizes
    if not sol.M.free_symbols & set(sol.q):
        return "M does not depend on q"
    if s["coefficients"] > MAX_COEFFICIENTS:
        return f"{s['coefficients']} dynamic coefficients (at most {MAX_COEFFICIENTS})"
    if s["rho_terms"] > MAX_RHO_TERMS:
        return f"an entry of M has {s['rho_terms']} terms in rho (at most {MAX_RHO_TERMS})"
    if s["entry_ops"] > MAX_ENTRY_OPS:
        return f"an entry of M has {s['entry_ops']} operations (at most {MAX_ENTRY_OPS})"
    ratio = _positive_definite_ratio(sol.robot, np.random.default_rng(SAMPLE_SEED))
    if not ratio > MIN_EIGENVALUE_RATIO:
        return f"M(q) is (nearly) singular: min/max eigenvalue {ratio:.1e}"
    return None


def solve(params: Params) -> Solution:
    sol = derive(params)
    if not sol.answers:
        sol.answers, sol.asked_T = _answers(params, sol)
    return sol


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), solution.answers)


# ---------------------------------------------------------------------------------------------------
# Answers
# ---------------------------------------------------------------------------------------------------
def _unit(kind_i: str, kind_k: str | None = None) -> str:
    if kind_k is None:
        return "N m" if kind_i == "R" else "N"
    return {"RR": "kg m^2", "RP": "kg m", "PR": "kg m", "PP": "kg"}[kind_i + kind_k]


RHO_NOTE = ("the lengths a_i, d_i belong to rho like the masses, so that Y depends on q and qdd only; "
            "the basis of rho is not unique: its number of coefficients is asked, and M(q) entry by entry")


def _origin_mistake(params: Params, sol: Solution, answer: Answer, k: int) -> tuple | None:
    """^n v_n typed for ^n v_cn (component k): the centre of mass taken at O_n, as when a_n is written
    for d_cn in ^n r_cn = (d_cn - a_n, 0, 0) (the printed solution's error 1 of June 2024)."""
    n, last = params.n, sol.steps[-1]
    wrong = display_form(last.v[k], sol.q)
    if not {s.name for s in sp.sympify(wrong).free_symbols} <= set(answer.variables):
        return None  # it needs a symbol the answer does not use: it cannot be typed in this field
    joint = params.joints[-1]
    if params.inertia != "generic" and joint.a:
        message = (f"a_{n} is written for d_c{n}: this is ^{n}v_{n}, the velocity of O_{n}; the centre of mass "
                   f"is at ^{n}r_c{n} = (d_c{n} - a_{n}, 0, 0), so add ^{n}ω_{n} × ^{n}r_c{n} "
                   "(the printed solution of June 2024 made this error)")
    else:
        message = (f"this is ^{n}v_{n}, the velocity of the origin O_{n}: the centre of mass needs "
                   f"^{n}v_c{n} = ^{n}v_{n} + ^{n}ω_{n} × ^{n}r_c{n}")
    return ("v_origin", message, wrong)


def _cosine_mistakes(params: Params, sol: Solution, entry: sp.Expr) -> list[tuple]:
    """c_{j-1} written for c_j in an entry of M (two revolute joints j-1, j): the printed regressor's
    error 2 of June 2024 (c2 for c3 in Y_35)."""
    out = []
    for j in range(2, params.n + 1):
        if params.joints[j - 1].kind == params.joints[j - 2].kind == "R":
            cos_j, cos_before = sp.cos(sol.q[j - 1]), sp.cos(sol.q[j - 2])
            if entry.has(cos_j):
                out.append((f"c{j - 1}_for_c{j}", f"c{j - 1} is written where c{j} belongs (cos q{j - 1} for cos q{j}; "
                            "the printed regressor of June 2024 has this error)", entry.xreplace({cos_j: cos_before})))
    return out


def _entry_variables(entry: sp.Expr, q) -> list:
    """The symbols of an entry of M(q) and every joint variable: M_ik(q) may be typed in any q_i
    (and c2 typed for c3 is then a wrong answer, not an unknown symbol)."""
    return sorted(sp.sympify(entry).free_symbols | set(q), key=lambda s: s.name)


def rho_count_with_known_lengths(sol: Solution) -> int:
    """The other reading of the count: the lengths a_i, d_i known, kept in Y (``known_parameters``)."""
    R = sol.robot
    return count_with_known(sol.M, sol.q, [s for s in R.params if s not in R.lengths], R.lengths)


def _answers(params: Params, sol: Solution) -> tuple[tuple[Answer, ...], tuple[int, ...]]:
    rng = np.random.default_rng(SAMPLE_SEED)
    n, kinds = params.n, params.kinds
    answers = []
    asked_T = tuple(i for i, step in enumerate(sol.steps, start=1) if sp.count_ops(step.T) <= MAX_T_OPS)
    for i in asked_T:
        answers.append(expression_answer(f"T{i}", f"T_{{{i}}}", display_form(sol.steps[i - 1].T, sol.q), rng, unit="J"))
    last = sol.steps[-1]
    for name, label, vector, unit in (("w", r"\omega_{%d}" % n, last.omega, "rad/s"),
                                      ("vc", r"v_{c%d}" % n, last.v_c, "m/s")):
        for k, axis in enumerate("xyz"):
            answer = expression_answer(f"{name}{n}_{axis}", rf"\left({{}}^{{{n}}}{label}\right)_{axis}",
                                       display_form(vector[k], sol.q), rng, unit=unit)
            if name == "vc" and (mistake := _origin_mistake(params, sol, answer, k)):
                answer = with_mistakes(answer, mistake)
            answers.append(answer)
    for i in range(n):
        for k in range(i, n):
            entry = sol.in_parameters(sol.M_rho[i, k])
            answers.append(with_mistakes(
                expression_answer(f"M{i + 1}{k + 1}", rf"M_{{{i + 1}{k + 1}}}(\boldsymbol q)", entry, rng,
                                  unit=_unit(kinds[i], kinds[k]), variables=_entry_variables(entry, sol.q)),
                *_cosine_mistakes(params, sol, entry)))
    answers.append(with_mistakes(
        number_answer("n_rho", r"\dim \boldsymbol\rho", sol.par.n_coefficients, rtol=0.0, atol=0.01, note=RHO_NOTE),
        ("lengths_known", "this is the count with the lengths a_i, d_i known and kept in Y: here they belong to "
         "ρ, and Y depends on q and q̈ only", rho_count_with_known_lengths(sol))))
    if sol.c_rho is not None:
        for i in range(n):
            answers.append(expression_answer(f"c{i + 1}", rf"c_{{{i + 1}}}(\boldsymbol q, \dot{{\boldsymbol q}})",
                                             sol.in_parameters(display_form(sol.c_rho[i], sol.q)), rng,
                                             unit=_unit(kinds[i])))
    if sol.g is not None:
        for i in range(n):
            answers.append(expression_answer(f"g{i + 1}", rf"g_{{{i + 1}}}(\boldsymbol q)", display_form(sol.g[i], sol.q), rng,
                                             unit=_unit(kinds[i])))
    return tuple(answers), asked_T


# ---------------------------------------------------------------------------------------------------
# Verification: Pinocchio, a second algorithm sharing no code with the derivation
# ---------------------------------------------------------------------------------------------------
class _Reference:
    """Pinocchio's numbers for the robot of a solution, at any (parameters, q, qd)."""

    def __init__(self, sol: Solution):
        self.sol = sol
        self.params = sol.robot.params
        self.builder = PinocchioBuilder(sol.robot.table, list(sol.robot.links), self.params)
        self.fill = np.random.default_rng(SAMPLE_SEED + 1)

    def state(self, point: dict):
        """(parameter values, g0, q, qd, qdd) at a sample point, filling what it does not fix."""
        sol = self.sol
        values = [point.get(s.name, v) for s, v in zip(self.params, _parameter_values(self.params, self.fill))]
        g0 = point.get(G0.name, float(self.fill.uniform(0.5, 2.0)))
        q = [point.get(s.name, float(self.fill.uniform(-math.pi, math.pi))) for s in sol.q]
        qd = [point.get(s.name, float(self.fill.uniform(-2, 2))) for s in sol.qd]
        qdd = [point.get(s.name, float(self.fill.uniform(-2, 2))) for s in sol.par.qdd]
        return values, g0, np.array(q), np.array(qd), np.array(qdd)

    def quantity(self, name: str, point: dict) -> float:
        """The answered quantity ``name`` (M12, c1, g2, T3, w3_x, vc3_y, ...) from Pinocchio at ``point``."""
        values, g0, q, qd, _ = self.state(point)
        model = self.builder.model(values, physical=False)  # an identity check: any numbers do
        data = model.createData()
        n = len(q)
        kind, index = name.rstrip("0123456789_xyz"), name[len(name.rstrip("0123456789_xyz")):]
        if kind == "M":
            return float(crba_M(model, q, data)[int(index[0]) - 1, int(index[1]) - 1])
        if kind == "c":
            model.gravity = pin.Motion(np.zeros(3), np.zeros(3))
            return float(pin.rnea(model, data, q, qd, np.zeros(n))[int(index) - 1])
        if kind == "g":
            model.gravity = pin.Motion(np.array([0.0, 0.0, -g0]), np.zeros(3))
            return float(pin.computeGeneralizedGravity(model, data, q)[int(index) - 1])
        links = link_velocities(self.builder, values, q, qd, physical=False)
        if kind == "T":
            return float(links[int(index) - 1]["T"])
        link, axis = index.split("_")
        key = {"w": "omega", "vc": "v_c", "v": "v"}[kind]
        return float(links[int(link) - 1][key]["xyz".index(axis)])


def verify(params: Params, sol: Solution) -> list[Check]:
    ref = _Reference(sol)
    rng = np.random.default_rng(SAMPLE_SEED + 2)
    n, checks = params.n, []

    # 1. M from the moving frames against the CRBA at random parameters and configurations
    M_f = sp.lambdify((sol.q, ref.params), sol.M, modules="numpy", cse=True)
    Y_f = sol.par.Y_num
    err_M = err_Y = 0.0
    for _ in range(5):
        values = _parameter_values(ref.params, rng)
        q, qdd = rng.uniform(-math.pi, math.pi, n), rng.normal(size=n)
        M_pin = crba_M(ref.builder.model(values, physical=False), q)
        scale = max(1.0, float(np.abs(M_pin).max()))
        err_M = max(err_M, float(np.abs(np.array(M_f(q, values), dtype=float) - M_pin).max()) / scale)
        rho = sol.par.rho_num(dict(zip(ref.params, values)))
        err_Y = max(err_Y, float(np.abs(Y_f(q, qdd) @ rho - M_pin @ qdd).max()) / scale)
    checks.append(Check("M(q) vs Pinocchio CRBA", err_M <= TOLERANCE,
                        f"max |M - M_CRBA| / max(1, |M|) = {err_M:.1e} at 5 random parameter values and q "
                        f"(bound {TOLERANCE:g})", err_M, TOLERANCE))
    checks.append(Check("Y rho vs M_CRBA qdd", err_Y <= TOLERANCE,
                        f"max |Y(q, qdd) rho - M_CRBA(q) qdd| / max(1, |M|) = {err_Y:.1e} at 5 random points "
                        f"(bound {TOLERANCE:g})", err_Y, TOLERANCE))

    # 2. minimality: the rank certificate and the count from Pinocchio alone
    r = sol.par.n_coefficients
    cert = rank_certificate(sol.par)
    checks.append(Check("rank certificate of Y", cert["rank"] == r,
                        f"rank of Y stacked over {cert['samples']} random (q, qdd) = {cert['rank']}, "
                        f"coefficients {r}, smallest/largest singular value with unit columns {cert['smallest_over_largest_sv']:.1e}",
                        float(abs(cert["rank"] - r)), 0.0))
    count = coefficient_count(sol.robot.table, list(sol.robot.links), ref.params)
    checks.append(Check("coefficient count from Pinocchio alone", count == r,
                        f"rank of M_CRBA qdd over random parameter samples = {count}, coefficients {r}",
                        float(abs(count - r)), 0.0))

    # 3. every expression answer at its own sample points
    worst, where, count = worst_at_points(sol.answers, ref.quantity)
    checks.append(Check("answers vs Pinocchio at their sample points", worst <= TOLERANCE,
                        f"max relative error {worst:.1e} (at {where}) over {count} "
                        f"expressions x 5 points: M (CRBA), T_i and ^nw_n, ^nv_cn (body velocities), c (RNEA), "
                        f"g (generalized gravity); bound {TOLERANCE:g}", worst, TOLERANCE))
    return checks


# ---------------------------------------------------------------------------------------------------
# Data, and the exam's draw (the words: helpers.statements.dynamics)
# ---------------------------------------------------------------------------------------------------
def data(params: Params, sol: Solution) -> dict:
    """The statement data, JSON-able: the DH table (symbolic lengths as names), joint types, inertias, gravity."""
    R = robot(params)
    rows = []
    for row, joint in zip(R.table.rows, params.joints):
        rows.append({"alpha": ALPHA_TEXT[joint.alpha], "a": plain_text(row.a), "d": plain_text(row.d),
                     "theta": plain_text(row.theta), "joint": row.joint})
    links = [{"m": plain_text(L.m), "r_c": [plain_text(x) for x in L.r_c], "I_c": [[plain_text(x) for x in row] for row in L.I_c.tolist()]}
             for L in R.links]
    return {"n": params.n, "joints": params.kinds, "dh": rows, "inertia": params.inertia, "links": links,
            "gravity": ["0", "0", "-g0"] if params.gravity else None,
            "figure_alt": words.figure_alt(params),
            "asked": [f"T{i}" for i in sol.asked_T] + [f"omega{params.n}", f"v_c{params.n}", "M", "n_rho"]
            + (["c"] if sol.c_rho is not None else []) + (["g"] if params.gravity else [])}


def june2024_params() -> Params:
    """The exam's Exercise 1 as a draw of this family: its DH table (``exams.june2024.ex1.TABLE``), cylinders."""
    from helpers.exams.june2024 import ex1

    joints = []
    for row in ex1.TABLE.rows:
        alpha = {v: k for k, v in ALPHA.items()}[sp.sympify(row.alpha)]
        joints.append(Joint(row.joint, alpha, row.a != 0, row.joint == "R" and row.d != 0,
                            0 if row.joint == "R" else int(sp.sympify(row.theta / (sp.pi / 2)))))
    return Params(tuple(joints), "cylinder", gravity=False, ask_c=False)
