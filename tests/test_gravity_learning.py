"""PD with gravity compensation and the iterative learning of gravity (``control.gravity_learning``).

Independent values: a pendulum worked here by hand (g = m g0 d cos q, alpha = m g0 d, each rest point a
scalar ``brentq`` on a bracket where the function is monotone), the 2R's alpha from the eigenvalue
formula of a 2 x 2 matrix, and Pinocchio (g, dg/dq, and the settling runs of ``gravity_learning_sim``,
whose forward dynamics is ``pin.aba``).
"""
import math
import time

import numpy as np
import pytest
from scipy.optimize import brentq

from helpers.control import gravity_learning as gl
from helpers.control import gravity_learning_sim as gs

G0 = 9.81
M, D = 2.0, 0.4
ALPHA = M * G0 * D  # the pendulum's alpha = max |d/dq (m g0 d cos q)|
PENDULUM = gl.Arm.pendulum(M, D, I=0.02)
ARM2 = gl.Arm((0.5, 0.4), (0.25, 0.2), (2.0, 1.5), (0.05, 0.03))


def rest_scalar(K, q_d, u):
    """The pendulum's rest point: K (q_d - q) + u = alpha cos q, unique for K > alpha (the left side minus
    the right side decreases strictly), bracketed by |q - q_d| <= (|u| + alpha) / K."""
    f = lambda q: K * (q_d - q) + u - ALPHA * math.cos(q)  # noqa: E731
    h = (abs(u) + ALPHA) / K + 1e-9
    return brentq(f, q_d - h, q_d + h, xtol=1e-15)


def iterate_scalar(K_P, gamma, q_d, q_0, N, update, u_0=0.0):
    q, u, qs, us = q_0, u_0, [q_0], [u_0]
    for _ in range(N):
        q = rest_scalar(gamma * K_P, q_d, u)
        u = update(q, u)
        qs.append(q)
        us.append(u)
    return np.array(qs), np.array(us)


# -------------------------------------------------------------------------------------------------
# Gravity and alpha
# -------------------------------------------------------------------------------------------------
def test_pendulum_gravity_and_bound_by_hand():
    for q in (-2.0, 0.0, 0.7, math.pi / 2, 3.0):
        assert gl.gravity(PENDULUM, [q])[0] == pytest.approx(ALPHA * math.cos(q), abs=1e-12)
        assert gl.gravity_jacobian(PENDULUM, [q])[0, 0] == pytest.approx(-ALPHA * math.sin(q), abs=1e-12)
    assert gl.gravity_bound(PENDULUM) == pytest.approx(ALPHA, rel=1e-14)
    assert gl.gravity_bound_row_sum(PENDULUM) == pytest.approx(ALPHA, rel=1e-14)


def test_2r_gravity_against_pinocchio_and_alpha_closed_form():
    m1, m2 = ARM2.m
    l1, _ = ARM2.l
    d1, d2 = ARM2.d
    c1, c2 = m1 * d1 + m2 * l1, m2 * d2
    alpha = G0 * (c1 + 2 * c2 + math.sqrt(c1**2 + 4 * c2**2)) / 2  # largest eigenvalue of g0 [[c1 + c2, c2], [c2, c2]]
    assert gl.gravity_bound(ARM2) == pytest.approx(alpha, rel=1e-13)
    assert gl.gravity_bound_row_sum(ARM2) == pytest.approx(G0 * (m1 * d1 + m2 * l1 + 2 * m2 * d2), rel=1e-13)
    err = gs.gravity_errors(ARM2, n_samples=100)
    assert err["g"] < 1e-12 and err["dg_dq"] < 1e-12
    assert err["sampled_alpha"] <= alpha * (1 + 1e-12)      # no sampled ||dg/dq||_2 above alpha
    assert err["sampled_alpha"] > 0.95 * alpha
    assert err["alpha_at_upright"] < 1e-12                   # and alpha is attained at (pi/2, 0)


def test_3r_alpha_against_pinocchio_sampling():
    arm = gl.Arm((0.5, 0.4, 0.3), (0.25, 0.2, 0.15), (2.0, 1.5, 1.0), (0.05, 0.03, 0.01))
    err = gs.gravity_errors(arm, n_samples=300, seed=3)
    assert err["g"] < 1e-12 and err["dg_dq"] < 1e-12
    assert err["sampled_alpha"] <= err["alpha"] * (1 + 1e-12) and err["alpha_at_upright"] < 1e-12
    assert gl.gravity_bound_row_sum(arm) >= err["alpha"]


# -------------------------------------------------------------------------------------------------
# PD + g(q_d), PD alone
# -------------------------------------------------------------------------------------------------
def test_pendulum_weak_gain_three_equilibria_by_hand_and_by_simulation():
    k, q_d = 0.5 * ALPHA, math.pi / 2       # g(q_d) = 0; (7) is k x = alpha sin x with x = q - pi/2
    x = brentq(lambda x: k * x - ALPHA * math.sin(x), 0.5, math.pi)
    eq = gl.pd_gravity_equilibria(PENDULUM, k, [q_d])
    assert len(eq) == 3
    assert eq[0].q[0] == pytest.approx(q_d, abs=1e-12) and not eq[0].stable   # k - alpha < 0: a maximum
    others = sorted(e.q[0] for e in eq[1:])
    assert others == pytest.approx([q_d - x, q_d + x], abs=1e-10)
    assert all(e.stable for e in eq[1:])                 # k - alpha sin(q) > 0 there
    lam, alpha, unique = gl.unique_equilibrium_condition(PENDULUM, k)
    assert (lam, unique) == (k, False) and alpha == pytest.approx(ALPHA)
    checked = gs.equilibrium_errors(PENDULUM, eq, k, 2 * math.sqrt(k * (0.02 + M * D**2)), [q_d])
    assert checked["residual"] < 1e-12 and checked["stability_disagreements"] == 0
    assert checked["stable_return"] < 1e-6          # a run from near a stable one comes back
    assert checked["unstable_departure"] > 0.1      # a run from near q_d leaves it
    assert checked["unlisted"] < 1e-6               # and every run ends at a listed equilibrium


def test_strong_gain_unique_equilibrium_2r():
    K_P = np.array([30.0, 20.0])                     # lambda_min = 20 > alpha = 15.9
    q_d = [math.pi / 3, -math.pi / 4]
    eq = gl.pd_gravity_equilibria(ARM2, K_P, q_d)
    assert len(eq) == 1 and np.allclose(eq[0].q, q_d, atol=1e-12) and eq[0].stable
    assert gl.unique_equilibrium_condition(ARM2, K_P)[2]


def test_2r_weak_gain_several_equilibria_checked_with_pinocchio():
    K_P = np.array([4.0, 3.0])                       # far below alpha
    q_d = [math.pi / 2, 0.0]                         # upright: q_d is a maximum of the potential
    eq = gl.pd_gravity_equilibria(ARM2, K_P, q_d)
    assert len(eq) >= 3
    model, data = gs.pinocchio_arm(ARM2)
    g_d = gs.pinocchio_gravity(model, data, q_d)
    for e in eq:
        assert np.abs(np.diag(K_P) @ (np.array(q_d) - e.q) + g_d - gs.pinocchio_gravity(model, data, e.q)).max() < 1e-10
    assert not eq[0].stable and np.allclose(eq[0].q, q_d)
    checked = gs.equilibrium_errors(ARM2, eq, K_P, [3.0, 1.0], q_d)
    assert checked["stability_disagreements"] == 0 and checked["unlisted"] < 1e-6


def test_pendulum_pd_steady_state_by_hand_and_by_simulation():
    k, q_d = 20.0, 0.4
    q_bar = brentq(lambda q: k * (q_d - q) - ALPHA * math.cos(q), q_d - 1, q_d + 1)
    assert gl.pd_steady_state(PENDULUM, k, [q_d])[0] == pytest.approx(q_bar, abs=1e-12)
    (only,) = gl.pd_steady_states(PENDULUM, k, [q_d])
    assert only.q[0] == pytest.approx(q_bar, abs=1e-12)
    run = gs.settle(PENDULUM, k, 2 * math.sqrt(k * (0.02 + M * D**2)), [q_d], [0.0], [q_d])
    assert run.settled and run.q[0] == pytest.approx(q_bar, abs=1e-7)
    assert gl.mistake_steady_state_at_q_d(PENDULUM, k, [q_d])[0] == q_d != pytest.approx(q_bar, abs=1e-3)


# -------------------------------------------------------------------------------------------------
# The learning scheme
# -------------------------------------------------------------------------------------------------
def test_pendulum_iterates_by_hand_and_the_contraction():
    K_P, gamma, q_d, q_0, N = 10.0, 2.0, 1.2, 0.0, 10   # gamma K_P = 20 > 2 alpha = 15.7
    qs, us = iterate_scalar(K_P, gamma, q_d, q_0, N, lambda q, u: gamma * K_P * (q_d - q) + u)
    it = gl.learning_iterates(PENDULUM, K_P, [q_d], gamma, N, q_0=[q_0])
    assert it.q[:, 0] == pytest.approx(qs, abs=1e-12) and it.u[:, 0] == pytest.approx(us, abs=1e-10)
    assert it.u[1:, 0] == pytest.approx(ALPHA * np.cos(qs[1:]), abs=1e-10)     # u_i = g(q_i) (16)
    rho = ALPHA / (gamma * K_P - ALPHA)
    assert gl.contraction_factor(PENDULUM, K_P, gamma) == pytest.approx(rho, rel=1e-14)
    e = np.abs(qs - q_d)
    assert np.all(e[2:] <= rho * e[1:-1] + 1e-15)                                # (19)
    assert np.all(e[2:] <= ALPHA * np.abs(np.diff(qs))[1:] / (gamma * K_P) + 1e-15)   # (18)
    q_inf, u_inf = gl.learning_limit(PENDULUM, [q_d])
    assert q_inf[0] == q_d and u_inf[0] == pytest.approx(ALPHA * math.cos(q_d))
    assert abs(it.q[-1, 0] - q_d) < 1e-2 * abs(it.q[1, 0] - q_d)
    cond = gl.convergence_conditions(PENDULUM, K_P, gamma)
    assert cond["a"] and cond["b"] and cond["contraction"]


def test_pendulum_contraction_factor_is_sharp_at_the_upright():
    """Near q_d = pi/2, g'(q_d) = -alpha and q_i - q_d -> -rho (q_{i-1} - q_d): rho is reached, alpha/(gamma K_P) is exceeded."""
    K_P, gamma, q_d = 10.0, 2.0, math.pi / 2
    qs, _ = iterate_scalar(K_P, gamma, q_d, q_d, 12, lambda q, u: gamma * K_P * (q_d - q) + u, u_0=1.0)
    e = qs - q_d
    rho = ALPHA / (gamma * K_P - ALPHA)
    assert e[-1] / e[-2] == pytest.approx(-rho, rel=1e-3)
    wrong = gl.mistake_factor_without_shift(PENDULUM, K_P, gamma)
    assert wrong == pytest.approx(ALPHA / (gamma * K_P)) and abs(e[-1] / e[-2]) > wrong


def test_pendulum_gain_between_alpha_and_two_alpha_does_not_converge():
    K_P, gamma, q_d = 1.5 * ALPHA, 1.0, math.pi / 2   # unique rest points, but the local factor is -2
    it = gl.learning_iterates(PENDULUM, K_P, [q_d], gamma, 8, u_0=[0.1], q_0=[q_d])
    e = np.abs(it.q[:, 0] - q_d)
    assert e[1] > 1e-3 and e[-1] > 10 * e[1]          # the error grows
    cond = gl.convergence_conditions(PENDULUM, K_P, gamma)
    assert cond["a"] and not cond["b"] and not cond["contraction"] and cond["rho"] == pytest.approx(2.0)
    assert gl.mistake_convergence_on_uniqueness(PENDULUM, K_P, gamma) is True   # gamma K_P > alpha: the wrong verdict


def test_2r_learning_against_pinocchio_simulation():
    K_P, gamma, q_d, N = np.array([30.0, 20.0]), 2.0, np.array([math.pi / 3, -math.pi / 4]), 5
    K_D = gs.critical_damping(ARM2, gamma * K_P, q_d)
    start = time.perf_counter()
    sol = gl.solve(ARM2, K_P, q_d, gamma, N, q_0=[0.2, 0.1])
    checked = gs.verify(ARM2, sol, K_P, K_D, q_d, gamma)
    elapsed = time.perf_counter() - start
    assert elapsed < 2.0                               # the hard bound (about 0.25 s measured)
    assert checked["learning"]["q"] < 1e-6 and checked["learning"]["u"] < 1e-4
    assert checked["steady_state"] < 1e-6
    assert checked["equilibria"]["stable_return"] < 1e-6
    assert checked["contraction_ratio"] <= 1 and checked["a_posteriori_ratio"] <= 1
    # the iterates by Pinocchio's gravity: u_i = g(q_i) and the rest equation (15)
    model, data = gs.pinocchio_arm(ARM2)
    K = gamma * np.diag(K_P)
    for i in range(1, N + 1):
        q_i, u_prev = sol.iterates.q[i], sol.iterates.u[i - 1]
        assert np.abs(K @ (q_d - q_i) + u_prev - gs.pinocchio_gravity(model, data, q_i)).max() < 1e-10
        assert np.abs(sol.iterates.u[i] - gs.pinocchio_gravity(model, data, q_i)).max() < 1e-10
    # the contraction (19), by hand from the iterates
    e = np.linalg.norm(sol.iterates.q - q_d, axis=1)
    rho = gl.gravity_bound(ARM2) / (gamma * 20.0 - gl.gravity_bound(ARM2))
    assert sol.rho == pytest.approx(rho) and np.all(e[2:] <= rho * e[1:-1] + 1e-14)
    assert sol.u_limit == pytest.approx(gs.pinocchio_gravity(model, data, q_d), abs=1e-12)


def test_settle_two_integrators_agree():
    K, q_d, u = np.diag([60.0, 40.0]), np.array([0.5, 0.3]), np.array([5.0, 1.0])
    K_D = gs.critical_damping(ARM2, K, q_d)
    a = gs.settle(ARM2, K, K_D, q_d, u, [0.0, 0.0])
    b = gs.settle(ARM2, K, K_D, q_d, u, [0.0, 0.0], method="solve_ivp")
    assert a.settled and b.settled and np.abs(a.q - b.q).max() < 1e-7
    assert np.abs(a.q - gl.rest_point(ARM2, K, q_d, u, [0.0, 0.0])).max() < 1e-7


# -------------------------------------------------------------------------------------------------
# Mistakes, each from its formula
# -------------------------------------------------------------------------------------------------
def test_mistaken_updates_recomputed():
    K_P, gamma, q_d, q_0, N = 10.0, 2.0, 1.2, 0.0, 4
    for fn, update in ((gl.mistake_update_without_previous, lambda q, u: gamma * K_P * (q_d - q)),
                       (gl.mistake_update_wrong_sign, lambda q, u: u - gamma * K_P * (q_d - q))):
        qs, us = iterate_scalar(K_P, gamma, q_d, q_0, N, update)
        it = fn(PENDULUM, K_P, [q_d], gamma, N, q_0=[q_0])
        assert it.q[:, 0] == pytest.approx(qs, abs=1e-12) and it.u[:, 0] == pytest.approx(us, abs=1e-10)
    right = gl.learning_iterates(PENDULUM, K_P, [q_d], gamma, N, q_0=[q_0])
    assert abs(gl.mistake_update_wrong_sign(PENDULUM, K_P, [q_d], gamma, N, q_0=[q_0]).q[-1, 0] - q_d) > \
        10 * abs(right.q[-1, 0] - q_d)


def test_mistaken_bounds_conditions_and_limit():
    assert gl.mistake_alpha_total_mass(ARM2) == pytest.approx(G0 * (2.0 + 1.5))
    assert gl.mistake_alpha_own_links(ARM2) == pytest.approx(G0 * (2.0 * 0.25 + 1.5 * 0.2))
    assert gl.mistake_alpha_own_links(ARM2) < gl.gravity_bound(ARM2)   # too small: would accept too weak a K_P
    lam, verdict = gl.mistake_condition_on_K_D(PENDULUM, 20.0)
    assert (lam, verdict) == (20.0, True) and not gl.unique_equilibrium_condition(PENDULUM, 5.0)[2]
    assert gl.mistake_limit_gravity_at_start(PENDULUM, [0.3])[0] == pytest.approx(ALPHA * math.cos(0.3))
    assert gl.mistake_factor_without_shift(ARM2, [30.0, 20.0], 2.0) == pytest.approx(gl.gravity_bound(ARM2) / 40.0)
    assert gl.mistake_convergence_on_uniqueness(PENDULUM, 5.0, 2.0) is (10.0 > ALPHA)


# -------------------------------------------------------------------------------------------------
# Bad inputs
# -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("call, name", [
    (lambda: gl.Arm((0.5,), (0.2,), (-1.0,), (0.1,)), "m"),
    (lambda: gl.Arm((0.5,), (0.2,), (1.0,), (-0.1,)), "I"),
    (lambda: gl.Arm((0.5, 0.4), (0.2,), (1.0, 1.0), (0.1, 0.1)), "d"),
    (lambda: gl.Arm((0.5,), (0.2,), (1.0,), (0.1,), g0=0.0), "g0"),
    (lambda: gl.learning_iterates(ARM2, [10.0, -1.0], [0.0, 0.0]), "K_P"),
    (lambda: gl.learning_iterates(ARM2, [[10.0, 1.0], [0.0, 10.0]], [0.0, 0.0]), "K_P"),
    (lambda: gl.learning_iterates(ARM2, 10.0, [0.0]), "q_d"),
    (lambda: gl.learning_iterates(ARM2, 10.0, [0.0, float("nan")]), "q_d"),
    (lambda: gl.learning_iterates(ARM2, 10.0, [0.0, 0.0], gamma=0.0), "gamma"),
    (lambda: gl.learning_iterates(ARM2, 10.0, [0.0, 0.0], n_iterations=0), "n_iterations"),
    (lambda: gl.learning_iterates(ARM2, 10.0, [0.0, 0.0], u_0=[1.0]), "u_0"),
    (lambda: gl.pd_gravity_equilibria(ARM2, True, [0.0, 0.0]), "K_P"),
    (lambda: gs.settle(ARM2, 10.0, -1.0, [0, 0], [0, 0], [0, 0]), "K_D"),
    (lambda: gs.settle(ARM2, 10.0, 1.0, [0, 0], [0, 0], [0, 0], method="euler"), "method"),
])
def test_bad_inputs_name_the_input(call, name):
    with pytest.raises(ValueError, match=rf"^{name}"):
        call()
