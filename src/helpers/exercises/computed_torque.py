"""Family ex9: trajectory tracking of a planar 2R arm by feedback linearization (computed torque).

A draw is a 2R arm (``robots.two_link``: lengths, masses, CoM distances, inertias) in a vertical plane,
gravity g0 = 9.81 m/s^2 along -y0, under the law of ``control.computed_torque`` (its eq. (1), with the
convention e = q_d - q there):

    tau = M(q) (qdd_d + K_D ed + K_P e) + c(q, qd) + g(q),     K_P = diag, K_D = diag.

Asked: the gains K_P, K_D that give joint i's error the natural frequency w_n,i and damping ratio zeta_i
(eq. (3)); tau at one instant (q, qd, q_d, qd_d, qdd_d given) with these gains; the error e(t*) of the
exact law from a given e(0), ed(0) (the closed form (4)); and the steady error of regulation to a
constant q_d when the controller's model has one link mass wrong by p % (eq. (6) of
``control.computed_torque_sim``, its root finder).

Verified independently: the printed coefficients a1 ... a5 against Pinocchio (CRBA, RNEA); tau by
Pinocchio's forward dynamics (ABA gives qdd = qdd_d + K_D ed + K_P e); the gains by the roots of
s^2 + K_D s + K_P (numpy); the linear error dynamics by a ``solve_ivp`` run of the nonlinear 2R with
Pinocchio's M, c, g under the exact law along a sinusoidal reference (``exact_law_check``), whose e(t*)
is the answer's; the mismatched regulation by a ``solve_ivp`` run to rest (``steady_error_check``), and
at the rest point the law of the wrong model holds Pinocchio's arm still (ABA gives qdd = 0).

Rejected: a draw where a typical mistake reads as the right answer (e.g. qd = 0 makes "c left out"
right; a joint with zeta = 1 on both joints makes "K_D from w_n alone" right); an |e_i(t*)| below
``MIN_ERROR`` (4 significant digits of a decayed error); a mismatched regulation with no rest point
near q_d (the library's ValueError), or one whose offset is below ``MIN_OFFSET`` or above
``MAX_OFFSET`` (the mass error would not show, or the rest point would not be "near" q_d).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from helpers.control import computed_torque as ct
from helpers.control import computed_torque_sim as cs
from helpers.exercises.variant import Variant, worded
from helpers.statements import computed_torque as words
from helpers.grading.answer import Check, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.robots import two_link

KEY = "ex9"
TITLE = "Trajectory tracking by computed torque"
G0 = 9.81                      # m/s^2, along -y0
MIN_ERROR = 2e-3               # rad: |e_i(t*)| at least this
MIN_OFFSET = 2e-3              # rad: max |e_ss,i| at least this
MAX_OFFSET = 0.3               # rad: and at most this
MODEL_BOUND = 1e-9             # printed coefficients vs Pinocchio, relative
LAW_BOUND = 1e-9               # |qdd_ABA - a| / (1 + |a|)
GAINS_BOUND = 1e-9             # w_n, zeta from the roots, relative
RUN_BOUND = 1e-6               # rad: simulated e(t) vs the closed form (4), and e(t*) vs the answer
STEADY_BOUND = 1e-6            # rad: the end of the mismatched run vs e_ss
REST_BOUND = 1e-8              # rad/s^2: ABA at the rest point under the wrong model's law
SETTLE = 2.0                   # the mismatched run lasts twice the exact loop's settling time (15 time constants)
RUN_POINTS = 201               # samples of [0, 2 t*]: t* is the middle one
ANSWER_ATOL = 1e-6             # rad, for the errors asked


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad, from x0 for q1 and relative for q2)."""

    lengths: tuple[float, float]
    masses: tuple[float, float]
    com: tuple[float, float]              # d_i: CoM of link i on its axis at d_i from joint i
    inertia: tuple[float, float]          # I_i about the CoM, normal to the plane
    omega_n: tuple[float, float]          # rad/s, per joint
    zeta: tuple[float, float]
    q: tuple[float, float]                # the instant of question 2
    qd: tuple[float, float]
    q_d: tuple[float, float]
    qd_d: tuple[float, float]
    qdd_d: tuple[float, float]
    e0: tuple[float, float]               # question 3: e(0), ed(0), t*
    ed0: tuple[float, float]
    t_star: float
    A: tuple[float, float]                # the check's reference q_d(t) = q_d + A sin(Omega t)
    Omega: tuple[float, float]
    q_reg: tuple[float, float]            # question 4: the constant q_d of the regulation
    link: int                             # 1 or 2: the link whose mass the controller's model has wrong
    percent: float                        # m_hat = (1 + percent/100) m

    @property
    def g0(self) -> float:
        """Gravity [m/s^2] along -y0, as the statement gives it (``G0``, the same in every draw)."""
        return G0

    @property
    def values(self) -> dict:
        return two_link.parameter_values(self.masses, self.com, self.inertia, self.lengths, G0)

    @property
    def estimated_values(self) -> dict:
        return cs.perturbed_values(self.values, {f"m{self.link}": self.percent})

    @property
    def reference(self) -> ct.Reference:
        return ct.Reference(self.q_d, self.qd_d, self.qdd_d)

    @property
    def check_reference(self) -> cs.SinusoidReference:
        return cs.SinusoidReference(self.q_d, self.A, self.Omega)

    @property
    def mass_hat(self) -> float:
        return self.masses[self.link - 1] * (1 + self.percent / 100)


def _r(x, digits=2) -> float:
    return float(round(float(x), digits))


def _signed(rng, lo, hi, digits=2) -> float:
    return _r(rng.choice([-1.0, 1.0]) * rng.uniform(lo, hi), digits)


def draw(rng: np.random.Generator) -> Params:
    lengths = (_r(rng.uniform(0.5, 1.0)), _r(rng.uniform(0.4, 0.9)))
    masses = (_r(rng.uniform(2.0, 8.0), 1), _r(rng.uniform(1.0, 5.0), 1))
    com = tuple(_r(rng.uniform(0.35, 0.65) * l) for l in lengths)
    inertia = tuple(_r(m * l * l / 12, 3) for m, l in zip(masses, lengths))
    omega_n = tuple(float(rng.integers(3, 9)) for _ in range(2))
    zeta = tuple(1.0 if rng.random() < 0.15 else _r(rng.uniform(0.4, 1.4)) for _ in range(2))
    q_d = (_r(rng.uniform(-1.5, 1.5)), _r(rng.uniform(-2.5, 2.5)))
    qd = tuple(_signed(rng, 0.2, 1.5) for _ in range(2))          # never 0: c(q, qd) must show
    qd_d = tuple(_r(x + _signed(rng, 0.1, 0.8)) for x in qd)
    qdd_d = tuple(_r(rng.uniform(-2.0, 2.0), 1) for _ in range(2))
    q = tuple(_r(x - _signed(rng, 0.05, 0.3)) for x in q_d)
    e0 = tuple(_signed(rng, 0.05, 0.4) for _ in range(2))
    ed0 = tuple(_r(rng.uniform(-1.0, 1.0)) for _ in range(2))
    t_star = _r(rng.uniform(0.2, 0.8))
    A = tuple(_r(rng.uniform(0.1, 0.4)) for _ in range(2))
    Omega = tuple(_r(rng.uniform(1.0, 3.0), 1) for _ in range(2))
    q_reg = (_r(rng.uniform(-1.2, 1.2)), _r(rng.uniform(-2.0, 2.0)))
    link = int(rng.integers(1, 3))
    percent = float(rng.choice([-1, 1]) * 5 * rng.integers(2, 9))
    return Params(lengths, masses, com, inertia, omega_n, zeta, q, qd, q_d, qd_d, qdd_d, e0, ed0, t_star, A, Omega,
                  q_reg, link, percent)


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    coefficients: tuple[float, ...]        # a1 ... a5 of the printed model (true masses)
    coefficients_hat: tuple[float, ...]    # the same for the controller's model of question 4
    law: ct.Solution                       # gains, e, ed, a, M, c, g, tau at the instant
    e_t: np.ndarray                        # e(t*) per joint
    e_ss: np.ndarray                       # steady error of the mismatched regulation
    mistakes: dict


def terms(params: Params) -> ct.ModelTerms:
    """The true arm's M, c, g (the library's Lagrangian model with the statement's numbers)."""
    return ct.ModelTerms.of(two_link.model(), params.values)


def estimated_terms(params: Params) -> ct.ModelTerms:
    """The controller's model of question 4: the link's mass scaled by (1 + p/100)."""
    return ct.ModelTerms.of(two_link.model(), params.estimated_values)


def solve(params: Params) -> Solution:
    true = terms(params)
    q, qd, ref = np.array(params.q), np.array(params.qd), params.reference
    law = ct.solve(true, q, qd, ref, params.omega_n, params.zeta)
    K_P, K_D = law.K_P, law.K_D
    e_t = np.array([ct.error_response([params.t_star], params.e0[i], params.ed0[i], params.omega_n[i],
                                      params.zeta[i])[0][0] for i in range(2)])
    e_ss = cs.steady_error(true, estimated_terms(params), params.q_reg, K_P)
    law_args = (true, q, qd, ref, K_P, K_D)
    mistakes = {
        "K_P": (("K_P_not_squared", "K_P is not squared: K_P,i = ω_n,i (it must be ω_n,i²)",
                 ct.mistake_K_P_not_squared(params.omega_n, params.zeta)[0]),),
        "K_D": (("K_D_without_zeta", "ζ is forgotten: K_D,i = 2ω_n,i (it must be 2ζ_i ω_n,i)",
                 ct.mistake_K_D_without_zeta(params.omega_n, params.zeta)[1]),),
        "tau": (("without_c", "the velocity terms are left out: τ = M(q)(q̈_d + K_D ė + K_P e) + g(q); "
                 "c(q, q̇) must be cancelled too", ct.mistake_without_c(*law_args)),
                ("without_g", "gravity is left out: τ = M(q)(q̈_d + K_D ė + K_P e) + c(q, q̇); g(q) must be "
                 "cancelled too", ct.mistake_without_g(*law_args)),
                ("without_M", "M is taken as the identity: τ = q̈_d + K_D ė + K_P e + c + g; the outer-loop "
                 "acceleration must be multiplied by M(q)", ct.mistake_without_M(*law_args)),
                ("error_sign", "the error's sign is flipped: τ = M(q)(q̈_d + K_D (q̇ − q̇_d) + K_P (q − q_d)) + c + g; "
                 "the error is e = q_d − q", ct.mistake_error_sign(*law_args))),
        "e_t": (("exponent_sign", "the envelope's exponent has the wrong sign: e^{+ζω_n t} in place of e^{−ζω_n t} "
                 "(the bracket kept), i.e. e^{2ζω_n t} times the right e(t)",
                 np.array([ct.mistake_exponent_sign([params.t_star], params.e0[i], params.ed0[i], params.omega_n[i],
                                                    params.zeta[i])[0] for i in range(2)])),),
    }
    return Solution(two_link.dynamic_coefficients(params.values), two_link.dynamic_coefficients(params.estimated_values), law, e_t,
                    e_ss, mistakes)


def answers(params: Params, sol: Solution):
    mk = sol.mistakes
    return (
        with_mistakes(vector_answer("K_P", r"(K_{P,1},\ K_{P,2})", sol.law.K_P, "1/s²",
                                    note="the diagonal of K_P"), *mk["K_P"]),
        with_mistakes(vector_answer("K_D", r"(K_{D,1},\ K_{D,2})", sol.law.K_D, "1/s",
                                    note="the diagonal of K_D"), *mk["K_D"]),
        with_mistakes(vector_answer("tau", r"\boldsymbol\tau", sol.law.tau, "N m"), *mk["tau"]),
        with_mistakes(vector_answer("e_t", r"\boldsymbol e(t^*)", sol.e_t, "rad", atol=ANSWER_ATOL,
                                    note="e = q_d − q"), *mk["e_t"]),
        vector_answer("e_ss", r"\boldsymbol e_{ss}", sol.e_ss, "rad", atol=ANSWER_ATOL, note="e_ss = q_d − q_ss"),
    )


def reject(params: Params) -> str | None:
    if min(abs(x) for x in params.qd) < 0.2:
        return "a joint velocity |q̇_i| below 0.2 rad/s: the velocity terms c(q, q̇) would hardly show"
    try:
        sol = solve(params)
    except ValueError as error:
        return f"the mismatched regulation has no rest point near q_d: {error}"
    small = [i + 1 for i in range(2) if abs(sol.e_t[i]) < MIN_ERROR]
    if small:
        return f"|e_{small[0]}(t*)| = {abs(sol.e_t[small[0] - 1]):.1e} rad is below {MIN_ERROR:g} rad: decayed too far"
    offset = float(np.abs(sol.e_ss).max())
    if offset < MIN_OFFSET:
        return f"the mass error leaves a steady error of only {offset:.1e} rad (below {MIN_OFFSET:g} rad)"
    if offset > MAX_OFFSET:
        return f"the mismatched regulation rests {offset:.2f} rad from q_d (above {MAX_OFFSET:g} rad): not a nearby rest point"
    dropped = [f"{a.name}: {name}" for a in answers(params, sol) for name, _, _ in sol.mistakes.get(a.name, ())
               if name not in {m.name for m in a.mistakes}]
    if dropped:
        return f"a typical mistake reads as the right answer ({', '.join(dropped)})"
    return None


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
def pinocchio_model(params: Params) -> pin.Model:
    return two_link.pinocchio_model(params.masses, params.com, params.inertia, params.lengths, G0)


def plant(params: Params) -> ct.ModelTerms:
    """The simulated arm: M, c, g from Pinocchio (``computed_torque_sim.pinocchio_terms``)."""
    return cs.pinocchio_terms(two_link.pinocchio_builder(), two_link.pinocchio_values(params.masses, params.com, params.inertia, params.lengths),
                             (0.0, -G0, 0.0))


def exact_run(params: Params, sol: Solution) -> cs.ExactCheck:
    """Pinocchio's arm under the exact law along q_d(t) = q_d + A sin(Omega t), from e(0), ed(0) of question 3,
    sampled at ``RUN_POINTS`` times of [0, 2 t*] (t* the middle one)."""
    ref = params.check_reference
    q0 = ref.q_0 - np.array(params.e0)
    qd0 = ref.A * ref.omega - np.array(params.ed0)
    return cs.exact_law_check(plant(params), terms(params), ref, sol.law.K_P, sol.law.K_D, q0, qd0,
                              2 * params.t_star, n_points=RUN_POINTS)


def steady_run(params: Params, sol: Solution) -> cs.SteadyErrorCheck:
    """Pinocchio's arm under the wrong model's law, from rest at q_d, over ``SETTLE`` times the library's
    settling time of the exact loop (the wrong model's loop is slower: its M_hat^{-1} M scales the gains)."""
    t_final = SETTLE * cs.settling_time(sol.law.K_P, sol.law.K_D)
    return cs.steady_error_check(plant(params), estimated_terms(params), params.q_reg, sol.law.K_P, sol.law.K_D,
                                 t_final=t_final)


def verify(params: Params, sol: Solution) -> list[Check]:
    out = []
    model = pinocchio_model(params)
    data = model.createData()
    worst = two_link.coefficient_model_error(model, sol.coefficients, np.random.default_rng(9))
    out.append(Check("printed model vs Pinocchio", bool(worst <= MODEL_BOUND),
                     f"M, c + g and g of the coefficients a1..a5 against CRBA, RNEA and the generalized gravity at 5 "
                     f"random states: max relative difference {worst:.1e} (bound {MODEL_BOUND:g})", float(worst), MODEL_BOUND))

    law = sol.law
    q, qd = np.array(params.q), np.array(params.qd)
    e, ed = np.array(params.q_d) - q, np.array(params.qd_d) - qd
    a = np.array(params.qdd_d) + law.K_D * ed + law.K_P * e
    qdd = np.array(pin.aba(model, data, q, qd, law.tau))
    err = float(np.abs(qdd - a).max() / (1.0 + np.abs(a).max()))
    out.append(Check("the law by Pinocchio's forward dynamics", bool(err <= LAW_BOUND),
                     f"ABA under τ gives q̈ = q̈_d + K_D ė + K_P e: max |q̈ − a| / (1 + |a|) = {err:.1e} (bound {LAW_BOUND:g})",
                     err, LAW_BOUND))

    err = 0.0
    for i in range(2):
        s = np.roots([1.0, law.K_D[i], law.K_P[i]])
        w = math.sqrt(abs(s[0] * s[1]))
        z = float(-(s[0] + s[1]).real / (2 * w))
        err = max(err, abs(w - params.omega_n[i]) / params.omega_n[i], abs(z - params.zeta[i]) / params.zeta[i])
    out.append(Check("the gains' closed-loop poles", bool(err <= GAINS_BOUND),
                     f"the roots s_1, s_2 of s² + K_D,i s + K_P,i (numpy) give ω_n,i = √(s_1 s_2) and ζ_i = −(s_1 + s_2)/(2ω_n,i): "
                     f"max relative difference {err:.1e} (bound {GAINS_BOUND:g})", err, GAINS_BOUND))

    run = exact_run(params, sol)
    mid = (RUN_POINTS - 1) // 2
    at_t = float(np.abs(run.e_simulated[mid] - sol.e_t).max())
    err = max(run.max_difference, at_t)
    out.append(Check("the nonlinear arm under the exact law", bool(err <= RUN_BOUND),
                     f"solve_ivp (DOP853) of the 2R with Pinocchio's M, c, g under the law along q_d(t) = q_d + A sin(Ωt), "
                     f"from e(0), ė(0) of question 3, {RUN_POINTS} samples over [0, 2t*]: max |e_sim − e_(4)| = "
                     f"{run.max_difference:.1e} rad, |e_sim(t*) − e(t*)| = {at_t:.1e} rad (bound {RUN_BOUND:g})",
                     err, RUN_BOUND))

    steady = steady_run(params, sol)
    err = float(np.abs(steady.e_simulated - sol.e_ss).max())
    out.append(Check("the mismatched regulation by simulation", bool(err <= STEADY_BOUND),
                     f"solve_ivp of Pinocchio's arm under the law of the wrong model, from rest at q_d, over "
                     f"{steady.run.t[-1]:.2f} s (30 time constants of the exact loop's slowest pole): |e(t_f) − e_ss| = {err:.1e} rad "
                     f"(bound {STEADY_BOUND:g})", err, STEADY_BOUND))

    q_ss = np.array(params.q_reg) - sol.e_ss
    ref = ct.Reference(params.q_reg, [0.0, 0.0], [0.0, 0.0])
    tau = ct.computed_torque(estimated_terms(params), q_ss, [0.0, 0.0], ref, law.K_P, law.K_D)
    err = float(np.abs(np.array(pin.aba(model, data, q_ss, np.zeros(2), tau))).max())
    out.append(Check("the rest point holds the true arm", bool(err <= REST_BOUND),
                     f"at q_ss = q_d − e_ss, at rest, the wrong model's law τ = M̂ K_P e_ss + ĝ: Pinocchio's ABA gives "
                     f"max |q̈| = {err:.1e} rad/s² (bound {REST_BOUND:g})", err, REST_BOUND))
    return out


# ---------------------------------------------------------------------------------------------------
# Data (answers.json; the words: helpers.statements.computed_torque)
# ---------------------------------------------------------------------------------------------------
def data(params: Params, sol: Solution) -> dict:
    return {
        "robot": "2R", "plane": "vertical", "g0": G0, "gravity": "-y0",
        "link_lengths": list(params.lengths), "masses": list(params.masses), "com_distances": list(params.com),
        "inertias": list(params.inertia),
        "dynamic_coefficients": [round(a, 6) for a in sol.coefficients],
        "model": "M = [[a1 + 2 a2 c2, a3 + a2 c2], [a3 + a2 c2, a3]], c = a2 s2 (-(2 qd1 qd2 + qd2^2), qd1^2), "
                 "g = (a4 c1 + a5 c12, a5 c12)",
        "coefficients": "a1 = I1 + m1 d1^2 + I2 + m2 (l1^2 + d2^2), a2 = m2 l1 d2, a3 = I2 + m2 d2^2, "
                        "a4 = g0 (m1 d1 + m2 l1), a5 = g0 m2 d2",
        "law": "tau = M(q) (qdd_d + K_D ed + K_P e) + c(q, qd) + g(q), e = q_d - q, K_P, K_D diagonal",
        "gains": {"omega_n": list(params.omega_n), "zeta": list(params.zeta)},
        "instant": {"q": list(params.q), "qd": list(params.qd), "q_d": list(params.q_d), "qd_d": list(params.qd_d),
                    "qdd_d": list(params.qdd_d)},
        "transient": {"e0": list(params.e0), "ed0": list(params.ed0), "t_star": params.t_star,
                      "model": "exact (the law's M, c, g are the arm's)"},
        "regulation": {"q_d": list(params.q_reg), "qd_d": [0.0, 0.0], "qdd_d": [0.0, 0.0], "link": params.link,
                       "percent": params.percent, "mass_hat": round(params.mass_hat, 12),
                       "start": "at rest at q_d", "gains": "those of question 1"},
        "check_reference": {"q_d(t)": "q_d + A sin(Omega t)", "q_d": list(params.q_d), "A": list(params.A),
                            "Omega": list(params.Omega)},
        "figure_alt": words.figure_alt(params),
    }


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), answers(params, solution))
