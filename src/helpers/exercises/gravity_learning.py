"""Family ex11: regulation by PD with gravity compensation, and the iterative learning of gravity.

A draw is a pendulum (n = 1) or a planar 2R arm (n = 2) in a vertical plane (gravity g0 along -y_0;
q_1 from the x_0 axis, q_2 relative to link 1; link i's centre of mass on its axis at d_i from joint i),
a diagonal position gain K_P, a set point q_d, an initial configuration q_0 and the gain gamma of the
learning scheme (u_0 = 0). The mathematics is ``control.gravity_learning`` (eqs. (1)-(22) there): the
bound alpha = max_q ||dg/dq||_2 (2-norm), the equilibria of PD + g(q_d), the rest q_bar of PD without
compensation, the iterates (15)-(16), their limit (q_d, g(q_d)) and the contraction factor
rho = alpha / (gamma lambda_min(K_P) - alpha).

Asked: alpha; the number of equilibria of PD + g(q_d) (q in R^n, angles not taken modulo 2 pi); q_bar;
q_1, u_1, q_2, u_2; u_inf; rho. Each typical mistake is a ``mistake_*`` function of the library.

Verified, independently of the closed forms and of the root finder:

- g, dg/dq against Pinocchio at random configurations, and alpha attained at the upright pose and
  never exceeded (``gravity_learning_sim.gravity_errors``);
- the learning iterates against the experiment: each iteration a settling run of the Pinocchio robot
  (``pin.aba``, LSODA) from the previous rest, the update read off the simulation (``learning_errors``);
- the equilibria by Pinocchio's g and dg/dq and by settling runs from beside each one
  (``equilibrium_errors``), and their number by a one-dimensional scan written here: with K_P
  diagonal, the second equation fixes q_2 as a function of sigma = q_1 + q_2 (g_2 depends on sigma
  alone), so the equilibria are the sign changes of one scalar function of sigma on a fine grid over
  the bounding box (12), evaluated with Pinocchio's gravity (a pendulum: the scalar equation itself);
- q_bar by a settling run of PD without compensation from rest at q_d;
- the contraction (19) and a posteriori (18) bounds on the iterates, and (21) ||u_i - g(q_d)|| <=
  alpha ||q_i - q_d|| with Pinocchio's g(q_d).

Rejected: no gamma of ``GAMMAS`` gives rho <= ``RHO_MAX``; lambda_min(K_P) within 5 % of alpha (the
verdict of the sufficient condition would hang on the data's rounding); an equilibrium near a fold
(an eigenvalue of K_P + dg/dq below ``FOLD`` alpha: its count is fragile); several rest points of PD
without compensation (q_bar would not be one answer); gravity nearly vanishing at q_d (nothing to
compensate: q_bar and q_d would read alike); a settling run slower than ``RATE_MIN`` (the check too slow).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from helpers.control import gravity_learning as gl
from helpers.control import gravity_learning_sim as gs
from helpers.exercises.variant import Variant, worded
from helpers.statements import gravity_learning as words
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes

KEY = "ex11"
TITLE = "PD with gravity compensation and iterative learning of gravity"
G0 = 9.81
N_ITERATIONS = 4                  # iterates computed and verified (two are asked)
GAMMAS = (2.0, 2.5, 3.0, 4.0)     # the learning gains drawn (the course's gamma >= 2)
RHO_MAX = 0.8                     # the contraction must be at least this fast
UNIQUE_MARGIN = 0.05              # |lambda_min(K_P) - alpha| / alpha below this: rejected
FOLD = 0.05                       # an eigenvalue of K_P + dg/dq at an equilibrium below FOLD alpha: rejected
GRAVITY_MIN = 0.15                # ||g(q_d)|| below this fraction of ||gbar||: rejected
DAMPING_FACTORS = (1.0, 0.7, 0.5, 0.35, 0.25)   # K_D of the PD runs: this times the critical damping for K_P
RATE_MIN = 1.0                    # [1/s] slowest decay rate of a settling run accepted
SCAN_STEP = 2e-3                  # [rad] grid of the one-dimensional scan of the equilibria
MODEL_BOUND = 1e-10               # g, dg/dq vs Pinocchio [N m], [N m/rad]
ITERATE_Q_BOUND, ITERATE_U_BOUND = 1e-6, 1e-4   # simulated iterates vs the root finder's [rad], [N m]
REST_BOUND = 1e-6                 # a run's rest vs the rest point [rad]
RESIDUAL_BOUND = 1e-9             # ||K_P (q_d - q_e) + g(q_d) - g(q_e)|| with Pinocchio's g [N m]


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad); K_P and the dampings diagonal."""

    lengths: tuple[float, ...]
    com: tuple[float, ...]            # d_i: the CoM of link i on its axis, at d_i from joint i
    masses: tuple[float, ...]
    inertia: tuple[float, ...]        # I_i about the CoM, normal to the plane
    K_P: tuple[float, ...]
    gamma: float
    q_d: tuple[float, ...]
    q_0: tuple[float, ...]            # the rest configuration where iteration 1 starts
    K_D: tuple[float, ...]            # damping of the learning runs (gain gamma K_P)
    K_D_pd: tuple[float, ...]         # damping of the PD runs (gain K_P)
    g0: float = G0

    @property
    def n(self) -> int:
        return len(self.masses)

    @cached_property
    def arm(self) -> gl.Arm:
        return gl.Arm(self.lengths, self.com, self.masses, self.inertia, self.g0)

    @property
    def robot(self) -> str:
        return "pendulum" if self.n == 1 else "2R"


def _r(x, digits=2) -> float:
    return float(round(float(x), digits))


def _gain(x: float) -> float:
    """A gain rounded to a short decimal: an integer from 10 up, else one decimal."""
    return _r(x, 0) if x >= 10 else _r(x, 1)


def draw(rng: np.random.Generator) -> Params:
    n = 1 if rng.random() < 0.4 else 2
    if n == 1:
        lengths = (_r(rng.uniform(0.3, 1.0)),)
        com = (_r(rng.uniform(0.4, 0.9) * lengths[0]),)
        masses = (_r(rng.uniform(1.0, 6.0), 1),)
    else:
        lengths = (_r(rng.uniform(0.4, 1.0)), _r(rng.uniform(0.3, 0.9)))
        com = tuple(_r(rng.uniform(0.35, 0.65) * l) for l in lengths)
        masses = (_r(rng.uniform(2.0, 8.0), 1), _r(rng.uniform(1.0, 5.0), 1))
    inertia = tuple(_r(m * l * l / 12, 3) for m, l in zip(masses, lengths))
    arm = gl.Arm(lengths, com, masses, inertia, G0)
    alpha = gl.gravity_bound(arm)
    weak = rng.random() < 0.4                       # lambda_min(K_P) < alpha: maybe several equilibria
    r_min = rng.uniform(0.6, 0.9) if weak else rng.uniform(1.15, 2.5)
    ratios = [r_min] if n == 1 else [r_min, r_min * rng.uniform(1.0, 1.8)]
    if n == 2 and rng.random() < 0.5:
        ratios.reverse()
    K_P = tuple(_gain(r * alpha) for r in ratios)
    lam = min(K_P)
    feasible = [g for g in GAMMAS if alpha / (g * lam - alpha) <= RHO_MAX] if lam > 0 else []
    gamma = float(rng.choice(feasible)) if feasible else GAMMAS[-1]
    if weak:  # near the upright pose, where -dg/dq is largest: several equilibria are likely
        q_d = (_r(rng.choice([-1, 1]) * rng.uniform(0.9, 1.45)),) if n == 1 else (
            _r(rng.uniform(0.7, 1.5)), _r(rng.uniform(-0.6, 0.6)))
    else:
        q_d = (_r(rng.uniform(-1.3, 1.3)),) + ((_r(rng.uniform(-1.6, 1.6)),) if n == 2 else ())
    q_0 = tuple(_r(x + rng.choice([-1, 1]) * rng.uniform(0.3, 1.0)) for x in q_d)
    K_D = tuple(_r(x) for x in np.diag(gs.critical_damping(arm, gamma * np.array(K_P), q_d)))
    K_D_pd = _pd_damping(arm, K_P, q_d)
    return Params(lengths, com, masses, inertia, K_P, gamma, q_d, q_0, K_D, K_D_pd)


@lru_cache(maxsize=64)
def _rest_points(arm: gl.Arm, K_P: tuple, q_d: tuple) -> tuple[tuple, tuple]:
    """(equilibria of PD + g(q_d), rest points of PD alone) by the library's search, kept for the draw's
    damping, its rejection and nothing else (``solve`` asks the library again)."""
    return (tuple(gl.pd_gravity_equilibria(arm, np.array(K_P), q_d)),
            tuple(gl.pd_steady_states(arm, np.array(K_P), q_d)))


def _pd_damping(arm: gl.Arm, K_P: tuple, q_d: tuple) -> tuple[float, ...]:
    """The damping of the PD runs: the library's critical damping for K_P at q_d, scaled by the first factor
    of DAMPING_FACTORS whose slowest run decays at 2 RATE_MIN, else by the one whose slowest run is fastest
    (at a stable equilibrium far from q_d, K_P + dg/dq can be much softer than K_P, and critical damping
    for K_P then overdamps it)."""
    base = np.diag(gs.critical_damping(arm, np.array(K_P), q_d))
    equilibria, steady = _rest_points(arm, K_P, q_d)
    points = [e.q for e in (*equilibria, *steady) if e.stable]
    best, best_rate = None, -math.inf
    for factor in DAMPING_FACTORS:
        K_D = tuple(_r(x) for x in factor * base)
        rate = min((gs.settling_rate(arm, np.array(K_P), K_D, q) for q in points), default=math.inf)
        if rate > best_rate:
            best, best_rate = K_D, rate
        if rate >= 2 * RATE_MIN:
            break
    return best


def _slowest_rate(params: Params, equilibria, steady, iterates) -> tuple[float, str]:
    """The slowest decay rate of the linearized closed loop at every rest point a check's run ends at."""
    arm, K_P = params.arm, np.array(params.K_P)
    rates = [(gs.settling_rate(arm, params.gamma * K_P, params.K_D, q), f"iterate q_{i}")
             for i, q in enumerate(iterates.q[1:], start=1)]
    rates += [(gs.settling_rate(arm, K_P, params.K_D_pd, e.q), "an equilibrium") for e in equilibria if e.stable]
    rates += [(gs.settling_rate(arm, K_P, params.K_D_pd, s.q), "the rest of PD alone") for s in steady]
    return min(rates)


def reject(params: Params) -> str | None:
    arm, K_P, q_d = params.arm, np.array(params.K_P), np.array(params.q_d)
    alpha, lam = gl.gravity_bound(arm), min(params.K_P)
    rho = gl.contraction_factor(arm, K_P, params.gamma)
    if not rho <= RHO_MAX:
        return f"no gamma in {GAMMAS} gives a contraction factor rho <= {RHO_MAX} (gamma = {params.gamma:g}: rho = {rho:.3f})"
    if abs(lam - alpha) < UNIQUE_MARGIN * alpha:
        return (f"lambda_min(K_P) = {lam:g} is within {UNIQUE_MARGIN:.0%} of alpha = {alpha:.4f}: "
                "the sufficient condition's verdict hangs on rounding")
    g_d = gl.gravity(arm, q_d)
    if np.linalg.norm(g_d) < GRAVITY_MIN * np.linalg.norm(gl.gravity_max(arm)):
        return (f"gravity nearly vanishes at q_d (||g(q_d)|| = {np.linalg.norm(g_d):.3f} N m): "
                "nothing to compensate")
    equilibria, steady = _rest_points(arm, params.K_P, params.q_d)
    worst = min(abs(e.hessian_eigenvalues).min() for e in equilibria)
    if worst < FOLD * alpha:
        return (f"an equilibrium is near a fold: an eigenvalue of K_P + dg/dq is {worst:.3f} < {FOLD} alpha "
                "(its count is fragile)")
    if len(steady) != 1:
        return f"PD without compensation has {len(steady)} rest points: q_bar would not be one answer"
    iterates = gl.learning_iterates(arm, K_P, q_d, params.gamma, N_ITERATIONS, q_0=params.q_0)
    rate, where = _slowest_rate(params, equilibria, steady, iterates)
    if rate < RATE_MIN:
        return f"a settling run is too slow: decay rate {rate:.3f} 1/s at {where} (< {RATE_MIN} 1/s)"
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    lib: gl.Solution
    q_bar: np.ndarray
    mistakes: dict

    @property
    def iterates(self) -> gl.Iterates:
        return self.lib.iterates

    @property
    def n_equilibria(self) -> int:
        return len(self.lib.equilibria)


def solve(params: Params) -> Solution:
    arm, K_P, q_d, gamma = params.arm, np.array(params.K_P), np.array(params.q_d), params.gamma
    lib = gl.solve(arm, K_P, q_d, gamma, N_ITERATIONS, q_0=params.q_0)
    (steady,) = lib.steady_states
    args = (arm, K_P, q_d, gamma, N_ITERATIONS)
    without = gl.mistake_update_without_previous(*args, q_0=params.q_0)
    sign = gl.mistake_update_wrong_sign(*args, q_0=params.q_0)
    at_q_d = gl.mistake_steady_state_at_q_d(arm, K_P, q_d)
    without_msg = ("the previous compensation is dropped from the update: uᵢ = γK_P(q_d − qᵢ) + uᵢ₋₁, "
                   "not γK_P(q_d − qᵢ)")
    sign_msg = "the correction has the wrong sign: uᵢ = uᵢ₋₁ + γK_P(q_d − qᵢ), not uᵢ₋₁ − γK_P(q_d − qᵢ)"
    mistakes = {
        "alpha": (("total_mass", "this is g₀(m₁ + … + mₙ), gravity times the total mass: α is the largest "
                   "‖∂g/∂q‖₂, with the lever arms", gl.mistake_alpha_total_mass(arm)),
                  ("own_links", "this is g₀(m₁d₁ + … + mₙdₙ), each link's own CoM only: link k also carries the "
                   "outer masses at distance l_k", gl.mistake_alpha_own_links(arm))),
        "q_bar": (("at_q_d", "this is q_d: without compensation PD rests where K_P(q_d − q̄) = g(q̄), with an "
                   "error unless g(q_d) = 0", at_q_d),),
        "q_1": (("at_q_d", "this is q_d: with u₀ = 0 the first iteration is PD without compensation (gain γK_P) "
                 "and rests where γK_P(q_d − q₁) = g(q₁)", gl.mistake_steady_state_at_q_d(arm, gamma * K_P, q_d)),),
        "u_1": (("wrong_sign", sign_msg, sign.u[1]),),
        "q_2": (("wrong_sign", sign_msg, sign.q[2]),),
        "u_2": (("without_previous", without_msg, without.u[2]), ("wrong_sign", sign_msg, sign.u[2])),
        "u_inf": (("at_start", "this is g(q₀), gravity at the initial configuration: the limit is g(q_d)",
                   gl.mistake_limit_gravity_at_start(arm, params.q_0)),),
        "rho": (("without_shift", "this is α/(γλ_min(K_P)): the triangle inequality costs α, "
                 "ρ = α/(γλ_min(K_P) − α)", gl.mistake_factor_without_shift(arm, K_P, gamma)),),
    }
    return Solution(lib, steady.q, mistakes)


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
def scanned_equilibria(params: Params, model=None) -> tuple[int, int]:
    """The number of equilibria of PD + g(q_d) by sign changes of one scalar function on a grid of step
    SCAN_STEP over the box (12), with Pinocchio's gravity, and the number of grid points.

    Pendulum: f(q) = k (q_d - q) + g(q_d) - g(q). 2R (K_P diagonal): g_2 depends on sigma = q_1 + q_2
    only, so the second equation gives q_2(sigma) = q_d2 + (g_2(q_d) - g_2(sigma, 0)) / k_2, and
    q_1 = sigma - q_2(sigma); the first equation is then f(sigma) = k_1 (q_d1 - q_1) + g_1(q_d) - g_1(q)."""
    model, data = gs.pinocchio_arm(params.arm) if model is None else model
    K, q_d = np.array(params.K_P), np.array(params.q_d)
    g_d = gs.pinocchio_gravity(model, data, q_d)
    # the box (12), written here from its statement: |q_j - q_dj| <= (|u_j| + g0 sum_{k >= j} c_k) / k_j
    m, l, d = np.array(params.masses), np.array(params.lengths), np.array(params.com)
    c = m * d + l * np.concatenate([np.cumsum(m[::-1])[::-1][1:], [0.0]])
    gbar = params.g0 * np.cumsum(c[::-1])[::-1]
    h = (np.abs(g_d) + gbar) / K
    if params.n == 1:
        grid = np.arange(q_d[0] - h[0], q_d[0] + h[0] + SCAN_STEP, SCAN_STEP)
        f = np.array([K[0] * (q_d[0] - q) + g_d[0] - gs.pinocchio_gravity(model, data, [q])[0] for q in grid])
    else:
        s_d = q_d.sum()
        grid = np.arange(s_d - h.sum(), s_d + h.sum() + SCAN_STEP, SCAN_STEP)
        f = np.empty(grid.size)
        for i, s in enumerate(grid):
            q2 = q_d[1] + (g_d[1] - gs.pinocchio_gravity(model, data, [s, 0.0])[1]) / K[1]
            q = np.array([s - q2, q2])
            f[i] = K[0] * (q_d[0] - q[0]) + g_d[0] - gs.pinocchio_gravity(model, data, q)[0]
    signs = np.sign(f)
    exact = int(np.count_nonzero(signs == 0))
    changes = int(np.count_nonzero(signs[:-1] * signs[1:] < 0))
    return changes + exact, grid.size


def verify(params: Params, sol: Solution) -> list[Check]:
    arm, K_P, q_d, gamma = params.arm, np.array(params.K_P), np.array(params.q_d), params.gamma
    K_D, K_D_pd = np.diag(params.K_D), np.diag(params.K_D_pd)
    model = gs.pinocchio_arm(arm)
    checks = []

    ge = gs.gravity_errors(arm, n_samples=20)
    alpha = sol.lib.alpha
    err = max(ge["g"], ge["dg_dq"], ge["alpha_at_upright"], max(0.0, ge["sampled_alpha"] - alpha))
    checks.append(Check("g, dg/dq and alpha vs Pinocchio", bool(err <= MODEL_BOUND),
                        f"computeGeneralizedGravity and its derivatives at 20 random configurations: max |g − g_pin| = "
                        f"{ge['g']:.1e} N m, max |dg/dq − dg/dq_pin| = {ge['dg_dq']:.1e} N m/rad; largest sampled "
                        f"‖dg/dq_pin‖₂ = {ge['sampled_alpha']:.4f} ≤ α = {alpha:.4f}, |α − ‖dg/dq_pin‖₂ at the upright "
                        f"pose| = {ge['alpha_at_upright']:.1e} (bound {MODEL_BOUND:g})", float(err), MODEL_BOUND))

    le = gs.learning_errors(arm, sol.iterates, K_P, K_D, q_d, gamma)
    err = max(le["q"] / ITERATE_Q_BOUND, le["u"] / ITERATE_U_BOUND)
    checks.append(Check("iterates vs the simulated learning", bool(err <= 1.0),
                        f"{N_ITERATIONS} settling runs of the Pinocchio robot (pin.aba, LSODA) under γK_P(q_d − q) − "
                        f"K_D q̇ + uᵢ₋₁, each from the previous rest, uᵢ updated from the simulated rest: max ‖qᵢ − "
                        f"qᵢ_sim‖ = {le['q']:.1e} rad (bound {ITERATE_Q_BOUND:g}), max ‖uᵢ − uᵢ_sim‖ = {le['u']:.1e} N m "
                        f"(bound {ITERATE_U_BOUND:g}); longest run {le['t_longest']:g} s", float(err), 1.0))

    ee = gs.equilibrium_errors(arm, sol.lib.equilibria, K_P, K_D_pd, q_d)
    unstable = [e for e in sol.lib.equilibria if not e.stable]
    ok = (ee["residual"] <= RESIDUAL_BOUND and ee["stability_disagreements"] == 0
          and ee["stable_return"] <= REST_BOUND and ee["unlisted"] <= REST_BOUND
          and (not unstable or ee["unstable_departure"] > 0.5 * gs.DELTA))
    departure = f", nearest end of a run from an unstable one {ee['unstable_departure']:.3f} rad" if unstable else ""
    checks.append(Check("equilibria by Pinocchio and by settling runs", bool(ok),
                        f"{sol.n_equilibria} equilibria: max residual ‖K_P(q_d − q_e) + g_pin(q_d) − g_pin(q_e)‖ = "
                        f"{ee['residual']:.1e} N m (bound {RESIDUAL_BOUND:g}), {ee['stability_disagreements']} stability "
                        f"verdicts against Pinocchio's dg/dq; runs of PD + g(q_d) from q_e ± {gs.DELTA:g} v: back to a "
                        f"stable one within {ee['stable_return']:.1e} rad{departure}, every run's end within "
                        f"{ee['unlisted']:.1e} rad of a listed equilibrium (bound {REST_BOUND:g})",
                        float(max(ee["residual"], ee["stable_return"], ee["unlisted"])), REST_BOUND))

    count, points = scanned_equilibria(params, model)
    checks.append(Check("number of equilibria by a one-dimensional scan", count == sol.n_equilibria,
                        f"sign changes of the reduced scalar equation ({'q' if params.n == 1 else 'σ = q₁ + q₂'}) on "
                        f"{points} points of step {SCAN_STEP:g} rad over the bounding box, Pinocchio's g: {count} "
                        f"roots, the root finder {sol.n_equilibria}", float(abs(count - sol.n_equilibria)), 0.0))

    run = gs.settle(arm, K_P, K_D_pd, q_d, np.zeros(params.n), q_d, model=model)
    err = float(np.linalg.norm(run.q - sol.q_bar)) if run.settled else math.inf
    checks.append(Check("PD without compensation by a settling run", bool(err <= REST_BOUND),
                        f"K_P(q_d − q) − K_D q̇ from rest at q_d, Pinocchio's robot: settled after {run.t:g} s at "
                        f"‖q − q̄‖ = {err:.1e} rad (bound {REST_BOUND:g})", err, REST_BOUND))

    it, rho = sol.iterates, sol.lib.rho
    e = gl.iterate_errors(it, q_d)[2:]
    tiny = 1e-12
    contraction = float(np.max((e - tiny) / np.maximum(gl.contraction_bounds(it, q_d, rho), tiny)))
    posteriori = float(np.max((e - tiny) / np.maximum(gl.a_posteriori_bounds(arm, it, K_P, gamma), tiny)))
    g_pin = gs.pinocchio_gravity(*model, q_d)
    u_err = np.linalg.norm(it.u[1:] - g_pin, axis=1)
    limit = float(np.max((u_err - tiny) / np.maximum(alpha * gl.iterate_errors(it, q_d)[1:], tiny)))
    worst = max(contraction, posteriori, limit)
    limit_err = float(np.abs(sol.lib.u_limit - g_pin).max())
    checks.append(Check("contraction bounds on the iterates", bool(worst <= 1.0 and limit_err <= MODEL_BOUND),
                        f"largest ratio ‖qᵢ − q_d‖ / (ρ‖qᵢ₋₁ − q_d‖) = {contraction:.3f} (19), ‖qᵢ − q_d‖ / "
                        f"(α‖qᵢ − qᵢ₋₁‖/(γλ_min)) = {posteriori:.3f} (18), ‖uᵢ − g_pin(q_d)‖ / (α‖qᵢ − q_d‖) = "
                        f"{limit:.3f} (21), i ≤ {N_ITERATIONS} (bound 1); |u_∞ − g_pin(q_d)| = {limit_err:.1e} N m",
                        worst, 1.0))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.gravity_learning)
# ---------------------------------------------------------------------------------------------------
def _answers(params: Params, sol: Solution):
    mk, it = sol.mistakes, sol.iterates
    def vec(name, label, value, unit):  # a number for a pendulum, a vector for a 2R
        value = np.ravel(value)
        answer = (number_answer(name, label, value[0], unit) if value.size == 1 else
                  vector_answer(name, label, value, unit))
        return with_mistakes(answer, *mk.get(name, ()))

    return (
        with_mistakes(number_answer("alpha", r"\alpha = \max_q \|\partial g/\partial q\|_2", sol.lib.alpha, "N m/rad"),
                      *mk["alpha"]),
        number_answer("n_equilibria", r"\text{number of equilibria of PD} + g(q_d)", sol.n_equilibria,
                      rtol=0.0, atol=0.01, note="solutions q in R^n, angles not taken modulo 2 pi"),
        vec("q_bar", r"\bar q \text{ (PD without compensation)}", sol.q_bar, "rad"),
        vec("q_1", r"q_1", it.q[1], "rad"),
        vec("u_1", r"u_1", it.u[1], "N m"),
        vec("q_2", r"q_2", it.q[2], "rad"),
        vec("u_2", r"u_2", it.u[2], "N m"),
        vec("u_inf", r"u_\infty = \lim_{i\to\infty} u_i", sol.lib.u_limit, "N m"),
        with_mistakes(number_answer("rho", r"\rho", sol.lib.rho), *mk["rho"]),
    )


def data(params: Params, sol: Solution | None = None) -> dict:
    return {
        "robot": params.robot, "n": params.n, "plane": "vertical", "g0": params.g0, "gravity": "-y0",
        "angles": "q1 from the x0 axis, counterclockwise; q2 of link 2 relative to link 1",
        "link_lengths": list(params.lengths), "com_distances": list(params.com), "masses": list(params.masses),
        "inertias": list(params.inertia),
        "K_P": list(params.K_P), "gamma": params.gamma, "q_d": list(params.q_d), "q_0": list(params.q_0),
        "u_0": [0.0] * params.n,
        "laws": {"pd_gravity": "tau = K_P (q_d - q) - K_D qdot + g(q_d)",
                 "pd": "tau = K_P (q_d - q) - K_D qdot",
                 "learning": "iteration i: tau = gamma K_P (q_d - q) - K_D qdot + u_{i-1}, from rest at q_{i-1} "
                             "until at rest at q_i; u_i = gamma K_P (q_d - q_i) + u_{i-1}"},
        "norm": "Euclidean for vectors, induced 2-norm (largest singular value) for matrices",
        "equilibria_counted": "q in R^n (angles not taken modulo 2 pi)",
        "simulation": {"K_D_learning": list(params.K_D), "K_D_pd": list(params.K_D_pd),
                       "K_D": "diag(2 sqrt(K_jj M_jj(q_d))), K = gamma K_P (learning) or K_P (PD runs)"},
        "iterations_verified": N_ITERATIONS,
        "figure_alt": words.figure_alt(params),
    }


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))
