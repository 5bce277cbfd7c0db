"""Family ex4: actuator fault detection with the generalized-momentum residual, as in Exercise 4 of June 2024.

A draw is a 2-DOF robot of a plane, RR, RP, PR or PP, from its DH table (``dh``, ``moving_frames``;
the PR is the exam's robot), in a vertical plane (gravity along one axis of the plane) or a
horizontal one (no gravity), under PD control with gravity compensation

    u = K_P (q_d - q) - K_D qd + g(q),      at rest at q_d when the fault appears (the exam: from rest at q = 0),

and an actuator fault u_f on one joint from the onset t0: a step of size a, or a ramp reaching a after
a rise time T. The model M(q) qdd + c(q, qd) + g(q) = u - u_f (``lagrange``), the momentum
p = M(q) qd, alpha_i = -1/2 qd^T dM/dq_i qd + g_i and the residual
r = K (int (u - alpha - r) dtau - (p - p(0))) (``control.residual``) give rdot = K (u_f - r): the
faulty joint's residual is the fault filtered at first order (``residual_response``), the others
stay zero.

Asked: M, c, g, alpha_i, p_i (expressions), r_j(t) of the faulty joint (an expression in t) and its
steady state, and which residuals respond (0/1 flags).

Verified: the model, p and alpha against Pinocchio (CRBA, RNEA, generalized gravity, Coriolis matrix)
at the answers' sample points; the closed form r_j(t) against rdot = k (u_f - r) (sympy); and a
simulated closed loop (``control.fault_sim``) sampled at 1 kHz, whose discrete residual follows
r_j(t), settles at a, while the other residual stays near zero.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import sympy as sp

from helpers.control.fault_sim import Fault, PDGravity, simulate_lsoda
from helpers.control.residual import (MomentumTerms, alpha, generalized_momentum, residual_from_momentum, residual_response,
                                     short_terms)
from helpers.exercises.variant import Variant, worded
from helpers.statements import fault as words
from helpers.statements.fault import unit_of
from helpers.statements.wording import plain_text
from helpers.grading.answer import (Answer, Check, expression_answer, number_answer, plain, vector_answer, worst_at_points)
from helpers.grading.mistakes import with_mistakes
from helpers.robots.lagrange import RobotModel
from helpers.robots.pinocchio_model import PinocchioBuilder, crba_M
from helpers.robots.planar_pair import (G0, STRUCTURES, UNIT_VECTORS, I_c1, d_c1, d_c2, l1, l2, m1, m2, model,
                                        structure)

KEY = "ex4"
TITLE = "Fault detection with the generalized-momentum residual"
SHAPES = ("step", "ramp")
RATE = 1000.0                        # samples per second of the simulated controller
SETTLE = 8.0                         # the run lasts until 8 time constants 1/k_j after the fault is complete
TOLERANCE = 1e-9                     # relative agreement of the model with Pinocchio
TRACKING_BOUND = 1e-3                # |r_j - r_j(t)| and |r_i| (i != j), relative to |a|
STEADY_BOUND = 2e-3                  # |r_j(t_final) - a| relative to |a|
SAMPLE_SEED = 20240612
ZETA = 0.7                           # damping ratio of each joint's PD loop at q_d (M_ii there)

T_SYMBOL = sp.Symbol("t", positive=True)


@dataclass(frozen=True)
class Params:
    """A draw: the robot, its plane, the controller, the residual gains, the fault and the simulation data."""

    kinds: str
    gravity: str | None               # "+z0", "-y0", ... or None for a horizontal plane
    values: tuple[float, ...]         # the link parameters (structure(kinds).params) for the simulation
    q_d: tuple[float, float]
    Kp: tuple[float, float]
    Kd: tuple[float, float]
    k: tuple[float, float]            # residual gains K = diag(k1, k2)
    shape: str
    joint: int                        # 0 or 1: the faulty joint
    size: float
    onset: float
    rise: float = 0.0                 # ramps only
    g0: float = 9.81
    q0: tuple[float, float] | None = None  # the initial configuration, at rest (default: q_d, the set point)

    def __post_init__(self):
        if self.kinds not in STRUCTURES:
            raise ValueError(f"kinds must be one of {STRUCTURES}, got {self.kinds!r}")
        if self.shape not in SHAPES:
            raise ValueError(f"shape must be one of {SHAPES}, got {self.shape!r}")
        if self.joint not in (0, 1):
            raise ValueError(f"joint must be 0 or 1, got {self.joint!r}")
        if self.shape == "ramp" and not self.rise > 0:
            raise ValueError(f"a ramp needs a positive rise time, got {self.rise!r}")

    @property
    def start(self) -> tuple[float, float]:
        return self.q_d if self.q0 is None else self.q0

    @property
    def fault(self) -> Fault:
        return Fault(self.shape, self.size, self.onset, self.joint, self.rise if self.shape == "ramp" else 1.0)

    @property
    def control(self) -> PDGravity:
        return PDGravity(self.q_d, self.Kp, self.Kd)

    @property
    def t_final(self) -> float:
        end = self.onset + (self.rise if self.shape == "ramp" else 0.0) + SETTLE / self.k[self.joint]
        return max(1.0, math.ceil(end * 10) / 10)

    def value_dict(self) -> dict:
        return {**dict(zip(structure(self.kinds).params, self.values)), G0: self.g0}


def _r(x: float, digits: int = 2) -> float:
    return float(round(float(x), digits))


def draw(rng: np.random.Generator) -> Params:
    kinds = str(rng.choice(STRUCTURES, p=[0.3, 0.25, 0.3, 0.15]))
    S = structure(kinds)
    gravity = str(rng.choice(S.gravities)) if rng.random() < 0.7 else None
    lengths = {l1: _r(rng.uniform(0.4, 1.0)), l2: _r(rng.uniform(0.4, 1.0))}
    values = []
    for p in S.params:
        if p in lengths:
            values.append(lengths[p])
        elif p in (m1, m2):
            values.append(_r(rng.uniform(1.0, 5.0) if p == m1 else rng.uniform(0.5, 3.0)))
        elif p in (d_c1, d_c2):
            values.append(_r(rng.uniform(0.3, 0.7) * lengths[l1 if p == d_c1 else l2]))
        else:  # I_ci: a rod of the link's mass and length, about its centre
            mass = values[S.params.index(m1 if p == I_c1 else m2)]
            values.append(_r(mass * lengths[l1 if p == I_c1 else l2] ** 2 / 12, 3))
    q_d = tuple(_r(rng.uniform(-1.0, 1.0) if kind == "R" else rng.uniform(-0.5, 0.5)) for kind in kinds)
    if kinds == "RP":  # q2 is the extension of the arm from the axis of joint 1
        q_d = (q_d[0], _r(rng.uniform(0.4, 1.0)))
    Kp = tuple(float(10 * rng.integers(2, 11) if kind == "R" else 10 * rng.integers(5, 21)) for kind in kinds)
    M = model(kinds, gravity).M_num(q_d, {**dict(zip(S.params, values)), G0: 9.81})
    Kd = tuple(_r(2 * ZETA * math.sqrt(kp * M[i, i]), 1) for i, kp in enumerate(Kp))  # damping ZETA at q_d
    k = tuple(float(rng.integers(5, 26)) for _ in range(2))
    shape = str(rng.choice(SHAPES))
    joint = int(rng.integers(0, 2))
    size = _r(rng.choice([-1, 1]) * rng.uniform(0.5, 5.0), 1)
    onset = _r(rng.uniform(0.0, 1.5))
    rise = _r(rng.uniform(0.2, 1.0), 1) if shape == "ramp" else 0.0
    return Params(kinds, gravity, tuple(values), q_d, Kp, Kd, k, shape, joint, size, onset, rise)


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    model: RobotModel
    p: sp.Matrix
    alpha: sp.Matrix
    response: list[tuple]             # the pieces of r_j(t) from the onset (``residual_response``)
    response_symbolic: list[tuple]    # the same with the symbols a, k, t0, T
    answers: tuple[Answer, ...] = ()


def _mass_unit(a: str, b: str) -> str:
    return {"RR": "kg m^2", "RP": "kg m", "PR": "kg m", "PP": "kg"}[a + b]


def _time_points(params: Params, rng: np.random.Generator) -> tuple[dict, ...]:
    """Sample times inside the piece of r_j(t) that is asked (the step's t >= t0, the ramp's [t0, t0 + T])."""
    span = params.rise if params.shape == "ramp" else 3.0 / params.k[params.joint]
    return tuple({T_SYMBOL.name: round(float(params.onset + span * x), 6)} for x in sorted(rng.uniform(0.05, 1.0, 5)))


def _answers(params: Params, sol: Solution) -> tuple[Answer, ...]:
    """The asked quantities, the expressions in their short form (``residual.short_terms``)."""
    short = short_terms(sol.model)
    rng = np.random.default_rng(SAMPLE_SEED)
    kinds, j = params.kinds, params.joint
    out = []
    for i in range(2):
        for k in range(i, 2):
            out.append(expression_answer(f"M{i + 1}{k + 1}", rf"M_{{{i + 1}{k + 1}}}(\boldsymbol q)", short["M"][i, k], rng,
                                         unit=_mass_unit(kinds[i], kinds[k])))
    for name, label, what in (("c", r"c_{%d}(\boldsymbol q, \dot{\boldsymbol q})", "force"),
                              ("g", r"g_{%d}(\boldsymbol q)", "force"),
                              ("alpha", r"\alpha_{%d}(\boldsymbol q, \dot{\boldsymbol q})", "force"),
                              ("p", r"p_{%d}(\boldsymbol q, \dot{\boldsymbol q})", "momentum")):
        for i in range(2):
            # alpha_i may be typed in the symbols of c_i and g_i too (and c_i + g_i is then a named mistake)
            variables = (sorted(set().union(*(sp.sympify(short[x][i]).free_symbols for x in ("alpha", "c", "g"))),
                                key=lambda s: s.name) if name == "alpha" else None)
            answer = expression_answer(f"{name}{i + 1}", label % (i + 1), short[name][i], rng,
                                       unit=unit_of(kinds[i], what), variables=variables)
            if name == "alpha":
                answer = _with_fitting_mistakes(answer, alpha_mistakes(params, i))
            out.append(answer)
    r_t = sol.response[0][2]
    points = _time_points(params, rng)
    f = sp.lambdify([T_SYMBOL], r_t, modules="math")
    interval = (f"t0 <= t <= t0 + T = {params.onset + params.rise:g} s" if params.shape == "ramp" else "t >= t0")
    out.append(with_mistakes(
        Answer(f"r{j + 1}_t", rf"r_{{{j + 1}}}(t)", "expression", unit_of(kinds[j], "force"), expression=plain(r_t),
               variables=(T_SYMBOL.name,), points=points,
               values=tuple(round(float(f(p[T_SYMBOL.name])), 12) for p in points), rtol=1e-6, atol=1e-9,
               note=f"for {interval} (t in seconds)"),
        *response_mistakes(params)))
    out.append(with_mistakes(
        number_answer(f"r{j + 1}_steady", rf"\lim_{{t\to\infty}} r_{{{j + 1}}}(t)", params.size,
                      unit=unit_of(kinds[j], "force")),
        ("back_to_zero", f"the residual does not return to zero: it follows the fault, r_{j + 1} \u2192 a while the "
         "fault lasts", 0.0)))
    out.append(with_mistakes(
        vector_answer("responds", r"(r_1, r_2)\ \text{respond}", [1.0 if i == j else 0.0 for i in range(2)],
                      rtol=0.0, atol=0.01, note="1 for a residual that departs from zero, 0 for one that stays at zero"),
        ("both", f"only r_{j + 1} responds: with K diagonal, \u1e59 = K(u_f \u2212 r) decouples the residuals, and u_f "
         f"acts on joint {j + 1} alone", [1.0, 1.0])))
    return tuple(out)


def _first_piece(pieces) -> sp.Expr:
    return pieces[0][2]


def response_mistakes(params: Params) -> list[tuple]:
    """Typical wrong r_j(t) on the asked piece, each ``residual_response`` with one datum wrong: the
    residual without its gain (k = 1: rdot = u_f - r), the time counted from 0 instead of the onset
    t0, and (a ramp) the response to a step of the same size."""
    j, rise = params.joint, (params.rise if params.shape == "ramp" else None)
    k = params.k[j]
    out = [("no_gain", f"this is the residual without its gain (k = 1): \u1e59 = K(u_f \u2212 r) with k_{j + 1} = {k:g}, "
            f"so its time constant is 1/k_{j + 1}",
            _first_piece(residual_response(params.shape, T_SYMBOL, params.size, params.onset, 1.0, rise))),
           ("from_zero", "the response starts at the onset: write it in t \u2212 t0, not t",
            _first_piece(residual_response(params.shape, T_SYMBOL, params.size, 0.0, k, rise)))]
    if params.shape == "ramp":
        out.append(("step_for_ramp", "this is the response to a step of size a: the fault is a ramp that reaches a "
                    "after T", _first_piece(residual_response("step", T_SYMBOL, params.size, params.onset, k))))
    return out


def alpha_mistakes(params: Params, i: int) -> list[tuple]:
    """Typical wrong alpha_i: c_i + g_i (the whole Coriolis term, as in the Lagrange equations), and
    +1/2 qd^T dM/dq_i qd + g_i (its sign flipped), from the library's model and ``residual.alpha``."""
    mo = model(params.kinds, params.gravity)
    a, g = alpha(mo)[i], mo.g[i]
    return [("c_plus_g", f"this is c_{i + 1} + g_{i + 1}: \u03b1_{i + 1} = \u2212\u00bd q\u0307\u1d40(\u2202M/\u2202q_{i + 1})q\u0307 "
             f"+ g_{i + 1}, since \u1e57 = u \u2212 \u03b1 holds part of c", mo.c[i] + g),
            ("sign_quadratic", f"the sign of \u00bd q\u0307\u1d40(\u2202M/\u2202q_{i + 1})q\u0307 is flipped: "
             f"\u03b1_{i + 1} = \u2212\u00bd q\u0307\u1d40(\u2202M/\u2202q_{i + 1})q\u0307 + g_{i + 1}", 2 * g - a)]


def _with_fitting_mistakes(answer: Answer, mistakes: list[tuple]) -> Answer:
    """``with_mistakes`` for the mistakes written in the answer's variables (a wrong formula that needs
    another symbol cannot be typed in the field)."""
    names = set(answer.variables)
    return with_mistakes(answer, *(m for m in mistakes if {s.name for s in sp.sympify(m[2]).free_symbols} <= names))


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
class _Reference:
    """Pinocchio's M, c, g, p and alpha for the DH robot, at any (parameters, q, qd)."""

    def __init__(self, params: Params):
        S = structure(params.kinds)
        self.structure = S
        self.builder = PinocchioBuilder(S.table, list(S.links), S.params)
        self.gravity = np.array(UNIT_VECTORS[params.gravity], dtype=float) if params.gravity else np.zeros(3)
        self.fill = np.random.default_rng(SAMPLE_SEED + 1)

    def quantity(self, name: str, point: dict) -> float:
        S = self.structure
        values = [point.get(s.name, float(self.fill.uniform(0.5, 2.0))) for s in S.params]
        g0 = point.get(G0.name, float(self.fill.uniform(0.5, 2.0)))
        q = np.array([point.get(s.name, float(self.fill.uniform(-math.pi, math.pi))) for s in S.table.q])
        qd = np.array([point.get(f"qd{i}", float(self.fill.uniform(-2, 2))) for i in (1, 2)])
        model = self.builder.model(values, physical=False)  # an identity check: any numbers do
        data = model.createData()
        model.gravity = pin.Motion(g0 * self.gravity, np.zeros(3))
        kind, i = name.rstrip("0123456789"), int(name[-1]) - 1
        M = crba_M(model, q, data)
        if kind == "M":
            return float(M[int(name[1]) - 1, int(name[2]) - 1])
        g = np.array(pin.computeGeneralizedGravity(model, data, q))
        if kind == "g":
            return float(g[i])
        if kind == "p":
            return float((M @ qd)[i])
        if kind == "c":
            return float(pin.rnea(model, data, q, qd, np.zeros(2))[i] - g[i])
        C = np.array(pin.computeCoriolisMatrix(model, data, q, qd))  # Mdot = C + C^T, c = C qd
        return float(g[i] - (C.T @ qd)[i])                          # alpha = c + g - Mdot qd = g - C^T qd


def simulate_residual(params: Params, rate: float = RATE):
    """The closed loop with the fault (compiled LSODA, sampled at ``rate``) and its discrete residual r(t_k)."""
    mo, values = model(params.kinds, params.gravity), params.value_dict()
    sim = simulate_lsoda(mo, values, params.control, params.fault, params.start, (0.0, 0.0), params.t_final, rate)
    p, beta = MomentumTerms(mo, values).along_vectorized(sim.q, sim.qd, sim.u)
    return sim, residual_from_momentum(sim.t, p, beta, np.diag(params.k))


def theory(params: Params, sol: Solution, t: np.ndarray) -> np.ndarray:
    """r_j(t_k) from the closed-form pieces (zero before the onset)."""
    out = np.zeros_like(t)
    for start, end, expr in sol.response:
        f = sp.lambdify([T_SYMBOL], expr, modules="numpy")
        inside = (t >= float(start)) & (t <= float(end))
        out[inside] = np.broadcast_to(f(t[inside]), t[inside].shape)
    return out


def verify(params: Params, sol: Solution) -> list[Check]:
    checks = []
    # 1. the model, p and alpha, at the answers' own sample points, against Pinocchio
    ref = _Reference(params)
    model_answers = [a for a in sol.answers if not a.name.startswith("r")]   # r_j(t) is checked below, by simulation
    worst, where, count = worst_at_points(model_answers, ref.quantity)
    checks.append(Check("M, c, g, p, alpha vs Pinocchio", worst <= TOLERANCE,
                        f"max relative error {worst:.1e} (at {where}) over {count} expressions x 5 points: CRBA, RNEA, "
                        f"generalized gravity, Coriolis matrix (alpha = g - C^T qd); bound {TOLERANCE:g}", worst, TOLERANCE))

    # 2. the closed form solves rdot = k (u_f - r) from r(t0) = 0, piece by piece and continuously (exact)
    k, t0, T, t = sp.nsimplify(params.k[params.joint]), sp.nsimplify(params.onset), sp.nsimplify(params.rise), T_SYMBOL
    a = sp.nsimplify(params.size)
    u_f = [a * (t - t0) / T, a] if params.shape == "ramp" else [a]
    residues, previous = [], sp.Integer(0)
    for (start, end, expr), u in zip(sol.response, u_f):
        residues.append(sp.simplify(sp.diff(expr, t) - k * (u - expr)))
        residues.append(sp.simplify(expr.subs(t, start) - previous))
        if end != sp.oo:
            previous = expr.subs(t, end)
    exact = all(x == 0 for x in residues)
    checks.append(Check("r_j(t) solves rdot = k (u_f - r)", exact,
                        f"sympy, exactly: rdot - k (u_f - r) = 0 on each of {len(sol.response)} piece(s), r(t0) = 0 and "
                        f"r continuous at the corners: {'all zero' if exact else residues}", 0.0 if exact else None, 0.0))

    # 3. the simulated closed loop and its discrete residual
    sim, r = simulate_residual(params)
    j, i = params.joint, 1 - params.joint
    scale = abs(params.size)
    track = float(np.abs(r[:, j] - theory(params, sol, sim.t)).max()) / scale
    other = float(np.abs(r[:, i]).max()) / scale
    steady = abs(float(r[-1, j]) - params.size) / scale
    moved = float(np.ptp(sim.q, axis=0).max())
    detail = (f"PD + gravity compensation with the fault, {sim.t.size} samples at {RATE:g} Hz over {params.t_final:g} s "
              f"(the robot moves by up to {moved:.2f}): ")
    checks.append(Check(f"simulated r{j + 1} follows r{j + 1}(t)", track <= TRACKING_BOUND,
                        detail + f"max |r{j + 1} - r{j + 1}(t)| / |a| = {track:.1e} (bound {TRACKING_BOUND:g})",
                        track, TRACKING_BOUND))
    checks.append(Check(f"simulated r{j + 1} settles at the fault", steady <= STEADY_BOUND,
                        f"|r{j + 1}(t_final) - a| / |a| = {steady:.1e} at t = {params.t_final:g} s, "
                        f"a = {params.size:g} (bound {STEADY_BOUND:g})", steady, STEADY_BOUND))
    checks.append(Check(f"simulated r{i + 1} stays at zero", other <= TRACKING_BOUND,
                        f"max |r{i + 1}| / |a| = {other:.1e} (bound {TRACKING_BOUND:g})", other, TRACKING_BOUND))
    return checks


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
def reject(params: Params) -> str | None:
    if abs(params.size) < 0.1:
        return f"fault size {params.size} too small to see"
    mo = model(params.kinds, params.gravity)
    M = mo.M_num(params.q_d, params.value_dict())
    for i in range(2):  # a well damped loop: damping ratio of each joint at q_d in [0.3, 3]
        zeta = params.Kd[i] / (2 * math.sqrt(params.Kp[i] * M[i, i]))
        if not 0.3 <= zeta <= 3.0:
            return f"joint {i + 1}: damping ratio {zeta:.2f} outside [0.3, 3]"
    return None


def solve(params: Params) -> Solution:
    mo = model(params.kinds, params.gravity)
    response = residual_response(params.shape, T_SYMBOL, params.size, params.onset, params.k[params.joint],
                                 params.rise if params.shape == "ramp" else None)
    symbolic = residual_response(params.shape, T_SYMBOL)
    sol = Solution(mo, generalized_momentum(mo), alpha(mo), response, symbolic)
    sol.answers = _answers(params, sol)
    return sol


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params), solution.answers)


# ---------------------------------------------------------------------------------------------------
# Data and the June 2024 instance (the words: helpers.statements.fault)
# ---------------------------------------------------------------------------------------------------
def data(params: Params) -> dict:
    S = structure(params.kinds)
    rows = [{"alpha": plain_text(row.alpha), "a": plain_text(row.a), "d": plain_text(row.d), "theta": plain_text(row.theta), "joint": row.joint}
            for row in S.table.rows]
    fault = {"shape": params.shape, "joint": params.joint + 1, "size": params.size, "onset": params.onset}
    if params.shape == "ramp":
        fault["rise"] = params.rise
    return {"robot": params.kinds, "plane": "vertical" if params.gravity else "horizontal", "figure_alt": words.figure_alt(params),
            "gravity": params.gravity, "dh": rows,
            "links": [{"m": plain_text(L.m), "r_c": [plain_text(x) for x in L.r_c], "I_c": [[plain_text(x) for x in row] for row in L.I_c.tolist()]}
                      for L in S.links],
            "control": {"law": "u = K_P (q_d - q) - K_D qd + g(q)", "K_P": list(params.Kp), "K_D": list(params.Kd),
                        "q_d": list(params.q_d), "q0": list(params.start), "qd0": [0.0, 0.0]},
            "residual_gains": list(params.k), "fault": fault,
            "simulation": {"values": {s.name: v for s, v in zip(S.params, params.values)}, "g0": params.g0,
                           "rate": RATE, "t_final": params.t_final}}


def june2024_params() -> Params:
    """Exercise 4 of June 2024 as a draw: the PR robot under gravity along its prismatic axis (+z0, pointing
    down), the book's numbers and controller (``exams.june2024.ex4``), a 2 N step on joint 1 at t = 0, k1 = k2 = 10."""
    from helpers.exams.june2024 import ex4
    from helpers.robots import pr_robot

    S = structure("PR")
    by_name = {s.name: v for s, v in ex4.VALUES.items()}
    values = tuple(by_name.get(s.name, ex4.L2 if s == l2 else None) for s in S.params)
    control = ex4.CONTROL
    return Params("PR", "+z0", values, tuple(control.q_d), tuple(control.Kp), tuple(control.Kd), (10.0, 10.0),
                  "step", 0, 2.0, 0.0, 0.0, by_name[pr_robot.g0.name], q0=(0.0, 0.0))

