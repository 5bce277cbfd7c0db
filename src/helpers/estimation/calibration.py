"""Kinematic calibration of a planar 2R or 3R arm: identify link lengths and joint offsets from measured positions.

**The parameters.** The arm has n = 2 or 3 revolute joints with parallel axes. The joint readings are q_i,
but the true joint angle is q_i + dtheta_i (an offset of the encoder's zero), and the true link lengths a_i
differ from the drawing's. Optionally the arm's base frame is not where the sensor assumes: a base rotation
beta about joint 1's axis and a base translation b = (b_x, b_y) of joint 1 from the sensor's origin. The
parameter vector is, in this order (``Setup.names``),

    phi = (a_1 .. a_n,  dtheta_1 .. dtheta_n,  [beta],  [b_x, b_y])        (P entries).

**Direct kinematics.** With the absolute angle of link i

    theta_{1..i} = beta + sum_{j <= i} (q_j + dtheta_j),      c_{1..i} = cos theta_{1..i}, s_{1..i} = sin ...

the end-effector position is

    p(q; phi) = b + sum_i a_i (c_{1..i}, s_{1..i}),                                      (1)

e.g. for 2R without base terms p = (a_1 c_1 + a_2 c_12, a_1 s_1 + a_2 s_12) with theta_1 = q_1 + dtheta_1,
theta_12 = theta_1 + q_2 + dtheta_2. When the sensor also measures the orientation (``Setup.angle``) the
measurement is y = (p, theta_e) with theta_e = theta_{1..n}, the last link's angle; otherwise y = p.

**The identification Jacobian** Phi(q; phi) = dy/dphi (r x P, r = 2 or 3) at one configuration, in closed
form: with z x (u, v) = (-v, u) the turn by 90 degrees and p_{i-1} the position of joint i,

    dp/da_i      = (c_{1..i}, s_{1..i}),
    dp/ddtheta_i = sum_{j >= i} a_j (-s_{1..j}, c_{1..j}) = z x (p - p_{i-1}),
    dp/dbeta     = z x (p - b)  (= dp/ddtheta_1),        dp/db = I_2,                    (2)
    dtheta_e/da_i = 0,  dtheta_e/ddtheta_i = 1,  dtheta_e/dbeta = 1,  dtheta_e/db = 0.

For m measured configurations q^(1) .. q^(m) the rows stack (the stacked measurement y has m r entries):

    Phi = [Phi(q^(1); phi); ...; Phi(q^(m); phi)]      (m r x P).                         (3)

**One least-squares correction step.** With the measured y_meas^(k) and the nominal parameters phi_nom,

    Dp = [y_meas^(1) - y(q^(1); phi_nom); ...],     Dphi = Phi# Dp,     phi = phi_nom + Dphi,      (4)

Phi# the Moore-Penrose pseudoinverse of Phi at phi_nom (``numpy.linalg.lstsq``: it minimizes |Dp - Phi Dphi|
and, when Phi is rank deficient, returns the **minimum-norm** minimizer, the one with no component in the
null space of Phi). The angle entries of Dp are wrapped to (-pi, pi]. (4) linearizes (1); repeating it from
the corrected phi is the **Gauss-Newton iteration**

    phi_{k+1} = phi_k + Phi(phi_k)# Dp(phi_k),      until |Dphi| < tol,                  (5)

which for noise-free data converges to parameters that reproduce every measurement exactly. Each
minimum-norm step lies in the row space of Phi, so a structurally unidentifiable direction (below), which
is a constant vector, keeps its nominal component: the estimate is the true phi up to that direction.

**Weights.** An orientation row is in rad, a position row in m. Stacking them as they are weights one
radian like one metre. The weighted step multiplies the angle rows of Phi and Dp by the stated weight
w [m/rad] (``Setup.angle_weight``), W = diag(1, 1, w) per measurement,

    Dphi = (W Phi)# (W Dp),                                                               (6)

the statistically right weight being w = sigma_p / sigma_theta (each row then has the same noise, see
``weight_from_noise``); w = 1 is the unweighted stacking.

**Identifiability.** The parameters seen by the data are the row space of the stacked Phi: its rank
(singular values above ``rcond`` times the largest) counts the identifiable combinations, and its null
space N (P x (P - rank)) holds the combinations Dphi that change no measurement to first order.

*Structurally unidentifiable* (for every data set): beta and dtheta_1 enter (1) only through their sum
beta + dtheta_1 (both turn the whole arm about joint 1's axis), so their columns of Phi are equal and
(beta - dtheta_1)/sqrt 2 is in N. Nothing else is: writing the columns as complex numbers, dp/da_k =
e^{i theta_{1..k}}, dp/ddtheta_i = i sum_{j >= i} a_j e^{i theta_{1..j}}, dp/db = (1, i), a combination
sum_k (x_k + i a_k sum_{i <= k} y_i) e^{i theta_{1..k}} + b-part vanishes for all q only when every
coefficient vanishes (the e^{i theta_{1..k}} have distinct frequencies in q, the b-part is constant), so
with position measurements alone every a_i, every dtheta_i (the sum of the offsets too) and b are
identifiable from rich data; without a base rotation the rank is P.

*Unidentifiable because of poor data*: a single configuration gives r equations for P unknowns; a joint k
at the same angle in every measurement never moves, so the links on its two sides (for k = 1: the base and
link 1) move as one rigid body and the data see only that body's shape, not a_{k-1}, a_k, dtheta_k
separately (2R with q_2 fixed: only the vector a_1 + a_2 e^{i(q_2 + dtheta_2)} turned by dtheta_1, two
numbers for four parameters, rank 2). ``identifiability`` returns the rank, a basis of N (the structural
direction first, then the directions each data cause explains, found as the null space of Phi over
generic configurations that share that cause, then what is left) and a reason per direction.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
import numpy as np
from scipy.linalg import lstsq as scipy_lstsq, qr
from scipy.optimize import least_squares

from helpers.robots import checks

#: Relative singular-value threshold of the rank and of the pseudoinverse (times the largest one).
RCOND = 1e-9
#: The Gauss-Newton iteration (5) stops when |Dphi| < TOL or after MAX_ITER steps.
TOL = 1e-12
MAX_ITER = 50


# -------------------------------------------------------------------------------------------------
# The parameters
# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Setup:
    """What is calibrated and measured: n joints (2 or 3), the optional base rotation beta and translation
    b in phi, whether the end-effector angle is measured too, and the angle rows' weight w [m/rad] of (6)."""

    n: int
    base_rotation: bool = False
    base_translation: bool = False
    angle: bool = False
    angle_weight: float = 1.0

    def __post_init__(self):
        n = checks.count(self.n, "n", 2)
        if n > 3:
            raise ValueError(f"n must be 2 or 3 (a planar 2R or 3R arm), got {self.n!r}")
        object.__setattr__(self, "n", n)
        for name in ("base_rotation", "base_translation", "angle"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        object.__setattr__(self, "angle_weight", checks.positive(self.angle_weight, "angle_weight"))

    @property
    def names(self) -> tuple[str, ...]:
        """The entries of phi in order: a_1.., dtheta_1.., [beta], [b_x, b_y]."""
        n = self.n
        out = [f"a_{i}" for i in range(1, n + 1)] + [f"dtheta_{i}" for i in range(1, n + 1)]
        if self.base_rotation:
            out.append("beta")
        if self.base_translation:
            out += ["b_x", "b_y"]
        return tuple(out)

    @property
    def size(self) -> int:
        """P, the number of parameters."""
        return 2 * self.n + self.base_rotation + 2 * self.base_translation

    @property
    def rows(self) -> int:
        """r, the measured entries per configuration: 2 (p) or 3 (p, theta_e)."""
        return 3 if self.angle else 2

    def index(self, name: str) -> int:
        """The position of the parameter ``name`` in phi."""
        if name not in self.names:
            raise ValueError(f"name must be one of {self.names}, got {name!r}")
        return self.names.index(name)


def parameter_vector(setup: Setup, a, dtheta, beta: float = 0.0, b=(0.0, 0.0)) -> np.ndarray:
    """phi = (a_1.., dtheta_1.., [beta], [b_x, b_y]) from its parts (beta, b used only if the setup has them)."""
    a = checks.positive_vector(a, setup.n, "a")
    dtheta = checks.finite_vector(dtheta, setup.n, "dtheta")
    parts = [a, dtheta]
    if setup.base_rotation:
        parts.append([checks.finite_number(beta, "beta")])
    if setup.base_translation:
        parts.append(checks.finite_vector(b, 2, "b"))
    return np.concatenate(parts)


def _phi(phi, setup: Setup, name: str = "phi") -> np.ndarray:
    phi = checks.finite_vector(phi, setup.size, name)
    if (phi[:setup.n] <= 0).any():
        raise ValueError(f"{name}: the link lengths a_1..a_{setup.n} must be > 0, got {phi[:setup.n]}")
    return phi


def _parts(phi: np.ndarray, setup: Setup):
    n = setup.n
    a, dtheta = phi[:n], phi[n:2 * n]
    k = 2 * n
    beta = phi[k] if setup.base_rotation else 0.0
    k += setup.base_rotation
    b = phi[k:k + 2] if setup.base_translation else np.zeros(2)
    return a, dtheta, beta, b


def _configurations(Q, setup: Setup, name: str = "Q") -> np.ndarray:
    Q = checks.finite_array(Q, name)
    if Q.ndim == 1 and Q.size == setup.n:
        Q = Q.reshape(1, -1)
    if Q.ndim != 2 or Q.shape[1] != setup.n or Q.shape[0] < 1:
        raise ValueError(f"{name} must be an m x {setup.n} array of joint readings (one row per configuration), "
                         f"got shape {Q.shape}")
    return Q


def _measured(y, m: int, setup: Setup, name: str = "y_measured") -> np.ndarray:
    y = checks.finite_array(y, name)
    if y.shape == (m * setup.rows,):
        y = y.reshape(m, setup.rows)
    if y.shape != (m, setup.rows):
        raise ValueError(f"{name} must have shape ({m}, {setup.rows}) (one measured "
                         f"{'(p_x, p_y, theta_e)' if setup.angle else '(p_x, p_y)'} per configuration), got {y.shape}")
    return y


def wrap(angle):
    """An angle (or array) wrapped to (-pi, pi]."""
    return -((np.pi - np.asarray(angle, dtype=float)) % (2 * np.pi) - np.pi)


# -------------------------------------------------------------------------------------------------
# (1) direct kinematics, (2)-(3) the identification Jacobian
# -------------------------------------------------------------------------------------------------
def _kinematics(Q: np.ndarray, phi: np.ndarray, setup: Setup):
    """theta_{1..i} (m x n), the joint positions p_0 = b, p_1 .. p_n (m x (n+1) x 2)."""
    a, dtheta, beta, b = _parts(phi, setup)
    theta = beta + np.cumsum(Q + dtheta, axis=1)
    links = a[None, :, None] * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    joints = np.concatenate([np.broadcast_to(b, (Q.shape[0], 1, 2)), b + np.cumsum(links, axis=1)], axis=1)
    return theta, joints


def _y(Q: np.ndarray, phi: np.ndarray, setup: Setup) -> np.ndarray:
    theta, joints = _kinematics(Q, phi, setup)
    p = joints[:, -1, :]
    return np.column_stack([p, theta[:, -1]]) if setup.angle else p


def angles(q, phi, setup: Setup) -> np.ndarray:
    """theta_{1..i} = beta + sum_{j<=i}(q_j + dtheta_j), i = 1..n, the links' absolute angles of (1) [rad]."""
    q = checks.finite_vector(q, setup.n, "q")
    return _kinematics(q.reshape(1, -1), _phi(phi, setup), setup)[0][0]


def direct_kinematics(q, phi, setup: Setup) -> np.ndarray:
    """Eq. (1): y(q; phi) = p = b + sum_i a_i (c_{1..i}, s_{1..i}) [m], followed by theta_e when the angle is measured."""
    q = checks.finite_vector(q, setup.n, "q")
    return _y(q.reshape(1, -1), _phi(phi, setup), setup)[0]


def stacked_kinematics(Q, phi, setup: Setup) -> np.ndarray:
    """y(q^(k); phi) for every configuration (row k of Q), as an m x r array (eq. (1) per row)."""
    return _y(_configurations(Q, setup), _phi(phi, setup), setup)


def _jacobians(Q: np.ndarray, phi: np.ndarray, setup: Setup) -> np.ndarray:
    """Eq. (2) for every configuration: m x r x P."""
    n, m = setup.n, Q.shape[0]
    theta, joints = _kinematics(Q, phi, setup)
    p = joints[:, -1, :]
    Phi = np.zeros((m, setup.rows, setup.size))
    Phi[:, 0, :n], Phi[:, 1, :n] = np.cos(theta), np.sin(theta)
    arm = p[:, None, :] - joints[:, :n, :]          # p - p_{i-1}, i = 1..n
    Phi[:, 0, n:2 * n], Phi[:, 1, n:2 * n] = -arm[..., 1], arm[..., 0]
    k = 2 * n
    if setup.base_rotation:
        Phi[:, :2, k] = Phi[:, :2, n]               # z x (p - b) = dp/ddtheta_1
        k += 1
    if setup.base_translation:
        Phi[:, 0, k], Phi[:, 1, k + 1] = 1.0, 1.0
    if setup.angle:
        Phi[:, 2, n:2 * n] = 1.0
        if setup.base_rotation:
            Phi[:, 2, 2 * n] = 1.0
    return Phi


def identification_jacobian(q, phi, setup: Setup) -> np.ndarray:
    """Eq. (2): Phi(q; phi) = dy/dphi at one configuration (r x P, columns in the order of ``setup.names``)."""
    q = checks.finite_vector(q, setup.n, "q")
    return _jacobians(q.reshape(1, -1), _phi(phi, setup), setup)[0]


def stacked_jacobian(Q, phi, setup: Setup) -> np.ndarray:
    """Eq. (3): the Phi(q^(k); phi) of every configuration stacked (m r x P)."""
    Q = _configurations(Q, setup)
    return _jacobians(Q, _phi(phi, setup), setup).reshape(-1, setup.size)


def _dp(Q: np.ndarray, y: np.ndarray, phi: np.ndarray, setup: Setup) -> np.ndarray:
    d = y - _y(Q, phi, setup)
    if setup.angle:
        d[:, 2] = wrap(d[:, 2])
    return d.reshape(-1)


def residual(Q, y_measured, phi, setup: Setup) -> np.ndarray:
    """Eq. (4): Dp = y_measured - y(q; phi), stacked (m r), angle entries wrapped to (-pi, pi]."""
    Q = _configurations(Q, setup)
    return _dp(Q, _measured(y_measured, Q.shape[0], setup), _phi(phi, setup), setup)


def _weights(setup: Setup, m: int, w: float | None = None) -> np.ndarray:
    """The diagonal of W (eq. (6)), m r entries: 1 for position rows, w for angle rows."""
    row = [1.0, 1.0] + ([setup.angle_weight if w is None else w] if setup.angle else [])
    return np.tile(row, m)


def weight_from_noise(sigma_p: float, sigma_theta: float) -> float:
    """The statistically right angle weight of (6), w = sigma_p / sigma_theta [m/rad] (equal noise in every row)."""
    return checks.positive(sigma_p, "sigma_p") / checks.positive(sigma_theta, "sigma_theta")


# -------------------------------------------------------------------------------------------------
# (4)-(6) the least-squares step and the Gauss-Newton iteration
# -------------------------------------------------------------------------------------------------
def pseudoinverse_solve(Phi, Dp, rcond: float = RCOND) -> tuple[np.ndarray, int]:
    """Dphi = Phi# Dp, the minimum-norm least-squares solution (``numpy.linalg.lstsq``), and the rank of Phi."""
    Phi = checks.finite_array(Phi, "Phi")
    Dp = checks.finite_vector(Dp, Phi.shape[0] if Phi.ndim == 2 else None, "Dp")
    if Phi.ndim != 2:
        raise ValueError(f"Phi must be a matrix, got shape {Phi.shape}")
    Dphi, _, rank, _ = np.linalg.lstsq(Phi, Dp, rcond=rcond)
    return Dphi, int(rank)


@dataclass(frozen=True)
class Step:
    """One correction step (4)/(6) from phi_nom: Dp, Phi, Dphi, phi = phi_nom + Dphi, the rank of Phi, and
    the weighted residual norms |W Dp| before (at phi_nom) and after (at phi, by (1), not the linearization)."""

    Dp: np.ndarray
    Phi: np.ndarray
    Dphi: np.ndarray
    phi: np.ndarray
    rank: int
    residual_before: float
    residual_after: float


def _step(Q, y, phi_nom, setup: Setup, rcond: float, w: float | None = None, columns=None) -> Step:
    m = Q.shape[0]
    W = _weights(setup, m, w)
    Dp = _dp(Q, y, phi_nom, setup)
    Phi = _jacobians(Q, phi_nom, setup).reshape(-1, setup.size)
    cols = np.arange(setup.size) if columns is None else np.asarray(columns)
    Dphi = np.zeros(setup.size)
    Dphi[cols], rank = pseudoinverse_solve(W[:, None] * Phi[:, cols], W * Dp, rcond)
    phi = phi_nom + Dphi
    return Step(Dp, Phi, Dphi, phi, rank, float(np.linalg.norm(W * Dp)),
                float(np.linalg.norm(W * _dp(Q, y, phi, setup))) if (phi[:setup.n] > 0).all() else math.inf)


def _inputs(Q, y_measured, phi_nom, setup: Setup, rcond: float):
    if not isinstance(setup, Setup):
        raise ValueError(f"setup must be a Setup, got {setup!r}")
    Q = _configurations(Q, setup)
    return Q, _measured(y_measured, Q.shape[0], setup), _phi(phi_nom, setup, "phi_nom"), checks.positive(rcond, "rcond")


def correction_step(Q, y_measured, phi_nom, setup: Setup, rcond: float = RCOND) -> Step:
    """Eq. (4) (eq. (6) with the setup's angle weight when the angle is measured): Dphi = (W Phi)# (W Dp),
    the minimum-norm solution when Phi is rank deficient; phi = phi_nom + Dphi."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    return _step(Q, y, phi_nom, setup, rcond)


@dataclass(frozen=True)
class Calibration:
    """The Gauss-Newton iteration (5): the estimate phi, the steps taken, whether |Dphi| < tol was reached,
    the weighted residual norm at every iterate (index 0: phi_nom) and the rank of Phi at the estimate."""

    phi: np.ndarray
    iterations: int
    converged: bool
    residual_norms: tuple[float, ...]
    rank: int


def _gauss_newton(Q, y, phi_nom, setup: Setup, rcond: float, tol: float, max_iter: int, w=None) -> Calibration:
    phi, norms = phi_nom.copy(), []
    for k in range(max_iter):
        s = _step(Q, y, phi, setup, rcond, w)
        norms.append(s.residual_before)
        if not math.isfinite(s.residual_after):
            raise ValueError(f"phi_nom: the Gauss-Newton step {k + 1} gives a link length <= 0 "
                             f"({s.phi[:setup.n]}): the nominal values are too far from the measurements")
        phi = s.phi
        if np.linalg.norm(s.Dphi) < tol:
            norms.append(s.residual_after)
            return Calibration(phi, k + 1, True, tuple(norms), s.rank)
    final = _step(Q, y, phi, setup, rcond, w)
    norms.append(final.residual_before)
    return Calibration(phi, max_iter, False, tuple(norms), final.rank)


def calibrate(Q, y_measured, phi_nom, setup: Setup, rcond: float = RCOND, tol: float = TOL,
              max_iter: int = MAX_ITER) -> Calibration:
    """Eq. (5): phi_{k+1} = phi_k + Phi(phi_k)# Dp(phi_k) from phi_nom (weighted as in (6)) until |Dphi| < tol."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    return _gauss_newton(Q, y, phi_nom, setup, rcond, checks.positive(tol, "tol"), checks.count(max_iter, "max_iter"))


# -------------------------------------------------------------------------------------------------
# Identifiability
# -------------------------------------------------------------------------------------------------
def _null_space(A: np.ndarray, rcond: float) -> tuple[int, np.ndarray]:
    """The rank of A (singular values > rcond times the largest) and an orthonormal basis of its null space."""
    _, s, Vt = np.linalg.svd(A, full_matrices=True)
    rank = int((s > rcond * s[0]).sum()) if s.size and s[0] > 0 else 0
    return rank, Vt[rank:].T


def structural_null_space(setup: Setup) -> np.ndarray:
    """The directions unidentifiable for every data set (P x k): (beta - dtheta_1)/sqrt 2 when beta is in phi."""
    if not setup.base_rotation:
        return np.zeros((setup.size, 0))
    v = np.zeros(setup.size)
    v[setup.index("beta")], v[setup.index("dtheta_1")] = 1 / math.sqrt(2), -1 / math.sqrt(2)
    return v[:, None]


def direction_name(v, setup: Setup, digits: int = 3) -> str:
    """A null direction in terms of the parameters, scaled so that its largest coefficient is 1, e.g.
    'beta - dtheta_1' or 'a_1 - 0.5 b_x + 0.87 b_y' (coefficients below 1e-9 of the largest dropped)."""
    v = checks.finite_vector(v, setup.size, "v")
    big = np.abs(v).max()
    if big == 0:
        raise ValueError("v must not be zero")
    v = v / v[np.flatnonzero(np.abs(v) > (1 - 1e-9) * big)[0]]
    terms = []
    for c, name in zip(v, setup.names):
        if abs(c) < 1e-9:
            continue
        mag = f"{abs(c):.{digits}g}"
        body = name if mag == "1" else f"{mag} {name}"
        terms.append(("- " if c < 0 else "+ ") + body)
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else "-" + text[1:]


def _constant_joints(Q: np.ndarray) -> list[int]:
    """The joints (0-based) whose reading is the same (mod 2 pi) in every configuration."""
    return [k for k in range(Q.shape[1]) if np.abs(wrap(Q[:, k] - Q[0, k])).max() < 1e-9]


_GENERIC = np.random.default_rng(20240612).uniform(-np.pi, np.pi, (24, 3))


def _cause_null_space(Q: np.ndarray, joints: list[int], phi: np.ndarray, setup: Setup, rcond: float) -> np.ndarray:
    """The null space of Phi over generic configurations (fixed pseudo-random) with the ``joints`` at their
    measured values: the directions every data set with those joints fixed leaves unseen."""
    G = _GENERIC[:, :setup.n].copy()
    G[:, joints] = Q[0, joints]
    return _null_space(_jacobians(G, phi, setup).reshape(-1, setup.size), rcond)[1]


def _new_directions(candidates: np.ndarray, explained: np.ndarray, N: np.ndarray) -> np.ndarray:
    """The part of span(candidates) inside span(N) and orthogonal to span(explained), orthonormal."""
    if candidates.shape[1] == 0:
        return candidates
    C = N @ (N.T @ candidates)                                   # into the data's null space
    if explained.shape[1]:
        C = C - explained @ (explained.T @ C)
    U, s, _ = np.linalg.svd(C, full_matrices=False)
    return U[:, s > 1e-6]


def _fixed_reason(joints: list[int], Q: np.ndarray, setup: Setup) -> str:
    def one(k: int) -> str:
        i = k + 1
        where = f"joint {i} is at q_{i} = {Q[0, k]:.4g} rad in every measurement"
        if i == 1:
            return (f"{where}, so the base and link 1 move as one rigid body: the data see only where joint 2 is and "
                    f"how link 2's zero is turned, not b, a_1 and dtheta_1 separately")
        end = "the end effector" if i == setup.n else f"joint {i + 1}"
        turn = "" if i == setup.n else f" and how link {i + 1}'s zero is turned"
        return (f"{where}, so links {i - 1} and {i} move as one rigid body: the data see only the vector from joint "
                f"{i - 1} to {end}{turn}, not a_{i - 1}, a_{i} and dtheta_{i} separately")
    listed = ", ".join(str(k + 1) for k in joints)
    return (f"poor data: {'; '.join(one(k) for k in joints)}; measure with joint{'s' if len(joints) > 1 else ''} "
            f"{listed} at other angles")


def _pivoted(C: np.ndarray) -> np.ndarray:
    """A basis of span(C) (orthonormal columns) with 1 on a pivot parameter of each direction and 0 on the
    other directions' pivots (column-pivoted QR of C^T picks the pivots), so each reads as 'pivot + ...'."""
    if C.shape[1] == 0:
        return C
    _, _, piv = qr(C.T, pivoting=True)
    B = C @ np.linalg.inv(C[piv[:C.shape[1]], :])
    B[np.abs(B) < 1e-12] = 0.0
    return B


@dataclass(frozen=True)
class Identifiability:
    """The rank of the stacked Phi (of P parameters) and its null space N: ``null_space`` an orthonormal basis
    (P x (P - rank)); ``directions`` the explained basis of the same space (columns grouped by cause, each 1 on
    its own pivot parameter), each named in the parameters (``names``) with its ``reasons`` and whether it is
    structural (true for every data set) or due to the data."""

    rank: int
    parameters: int
    null_space: np.ndarray
    directions: np.ndarray
    names: tuple[str, ...]
    reasons: tuple[str, ...]
    structural: tuple[bool, ...]

    @property
    def identifiable(self) -> bool:
        """Every parameter identifiable: rank = P."""
        return self.rank == self.parameters


def identifiability(Q, phi, setup: Setup, rcond: float = RCOND) -> Identifiability:
    """The rank of the stacked Phi of (3) at phi and its null space, each direction with a reason: first the
    structural one (beta with dtheta_1), then the joints fixed in every measurement (each cause's directions
    from the null space of Phi over generic configurations sharing it), then what the data leave for no
    common cause (a single configuration, too few equations, or special configurations)."""
    if not isinstance(setup, Setup):
        raise ValueError(f"setup must be a Setup, got {setup!r}")
    Q, phi = _configurations(Q, setup), _phi(phi, setup)
    rcond = checks.positive(rcond, "rcond")
    m = Q.shape[0]
    rank, N = _null_space(_jacobians(Q, phi, setup).reshape(-1, setup.size), rcond)
    groups: list[tuple[np.ndarray, str, bool]] = []
    explained = np.zeros((setup.size, 0))

    def add(directions: np.ndarray, reason: str, is_structural: bool):
        nonlocal explained
        if directions.shape[1]:
            groups.append((directions, reason, is_structural))
            explained = np.column_stack([explained, directions])

    if N.shape[1]:
        add(_new_directions(structural_null_space(setup), explained, N),
            "structural: beta and dtheta_1 enter p only through their sum beta + dtheta_1 (both turn the whole arm "
            "about joint 1's axis), so their columns of Phi are equal; only the sum is identifiable, fix one of them "
            "(e.g. beta = 0)", True)
        if m > 1:
            fixed = _constant_joints(Q)
            for joints in [[k] for k in fixed] + ([fixed] if len(fixed) > 1 else []):
                add(_new_directions(_cause_null_space(Q, joints, phi, setup, rcond), explained, N),
                    _fixed_reason(joints, Q, setup), False)
        rest = N - explained @ (explained.T @ N)
        U, s, _ = np.linalg.svd(rest, full_matrices=False)
        rest = U[:, s > 1e-6][:, :N.shape[1] - explained.shape[1]]
        if m == 1:
            why = (f"poor data: a single configuration gives {setup.rows} equations for {setup.size} parameters; "
                   "measure several different configurations")
        elif m * setup.rows < setup.size:
            why = (f"poor data: {m} configurations give {m * setup.rows} equations for {setup.size} parameters; "
                   "measure more configurations")
        else:
            why = ("poor data: these configurations are special (no joint is fixed, yet the columns of Phi are "
                   "dependent on them); measure more, and more different, configurations")
        add(rest, why, False)
    cols, reasons, structural = [], [], []
    for directions, reason, is_structural in groups:
        B = _pivoted(directions)
        cols.append(B)
        reasons += [reason] * B.shape[1]
        structural += [is_structural] * B.shape[1]
    D = np.column_stack(cols) if cols else np.zeros((setup.size, 0))
    return Identifiability(rank, setup.size, N, D, tuple(direction_name(v, setup) for v in D.T),
                           tuple(reasons), tuple(structural))


def identifiable_part(dphi, setup: Setup) -> np.ndarray:
    """dphi with its component along the structural null space removed (what data can determine)."""
    dphi = checks.finite_vector(dphi, setup.size, "dphi")
    S = structural_null_space(setup)
    return dphi - S @ (S.T @ dphi)


# -------------------------------------------------------------------------------------------------
# Data for the family
# -------------------------------------------------------------------------------------------------
def configurations(rng: np.random.Generator, m: int, n: int, low: float = -math.pi, high: float = math.pi,
                   fixed: dict | None = None) -> np.ndarray:
    """m joint-reading vectors (m x n) uniform in [low, high); ``fixed`` {joint (1-based): value} holds a joint
    at one value in every row (poor data, see ``identifiability``)."""
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy Generator (np.random.default_rng(seed)), got {rng!r}")
    m, n = checks.count(m, "m"), checks.count(n, "n", 2)
    low, high = checks.finite_number(low, "low"), checks.finite_number(high, "high")
    if not high > low:
        raise ValueError(f"high must be > low, got low = {low}, high = {high}")
    Q = rng.uniform(low, high, (m, n))
    for joint, value in (fixed or {}).items():
        j = checks.count(joint, "fixed joint", 1)
        if j > n:
            raise ValueError(f"fixed joint must be between 1 and {n}, got {joint!r}")
        Q[:, j - 1] = checks.finite_number(value, f"fixed[{joint}]")
    return Q


def measurements(Q, phi_true, setup: Setup, sigma_p: float = 0.0, sigma_theta: float = 0.0,
                 rng: np.random.Generator | None = None) -> np.ndarray:
    """The measured y (m x r) from the 'true' parameters by (1), plus independent Gaussian noise of standard
    deviation sigma_p [m] on each position coordinate and sigma_theta [rad] on the angle (rng needed if noisy)."""
    Q = _configurations(Q, setup)
    y = _y(Q, _phi(phi_true, setup, "phi_true"), setup)
    sigma_p, sigma_theta = checks.nonnegative(sigma_p, "sigma_p"), checks.nonnegative(sigma_theta, "sigma_theta")
    if sigma_p > 0 or (setup.angle and sigma_theta > 0):
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy Generator when there is noise, got {rng!r}")
        y[:, :2] += sigma_p * rng.standard_normal((Q.shape[0], 2))
        if setup.angle:
            y[:, 2] += sigma_theta * rng.standard_normal(Q.shape[0])
    return y


# -------------------------------------------------------------------------------------------------
# Independent checks
# -------------------------------------------------------------------------------------------------
def jacobian_fd(Q, phi, setup: Setup, h: float = 1e-6) -> np.ndarray:
    """The stacked Phi by central differences of (1): (y(phi + h e_j) - y(phi - h e_j)) / 2h, column by column."""
    Q, phi = _configurations(Q, setup), _phi(phi, setup)
    h = checks.positive(h, "h")
    cols = []
    for j in range(setup.size):
        e = np.zeros(setup.size)
        e[j] = h
        d = _y(Q, phi + e, setup) - _y(Q, phi - e, setup)
        if setup.angle:
            d[:, 2] = wrap(d[:, 2])
        cols.append(d.reshape(-1) / (2 * h))
    return np.column_stack(cols)


def jacobian_error(Q, phi, setup: Setup, h: float = 1e-6) -> float:
    """max |Phi (closed form, (2)-(3)) - Phi (central differences)|."""
    return float(np.abs(stacked_jacobian(Q, phi, setup) - jacobian_fd(Q, phi, setup, h)).max())


def step_error(step: Step, setup: Setup, rcond: float = RCOND) -> float:
    """The step (4) against SciPy's LAPACK ``gelsy`` least-squares (complete orthogonal factorization, also
    minimum-norm; numpy's lstsq uses the SVD, ``gelsd``): max |Dphi - Dphi_gelsy| on the same W Phi, W Dp."""
    m = step.Dp.size // setup.rows
    W = _weights(setup, m)
    other = scipy_lstsq(W[:, None] * step.Phi, W * step.Dp, cond=rcond, lapack_driver="gelsy")[0]
    return float(np.abs(step.Dphi - other).max())


@dataclass(frozen=True)
class LeastSquaresCheck:
    """``scipy.optimize.least_squares`` (trust-region reflective, its own finite-difference Jacobian) from
    phi_nom on the weighted residual W Dp: its estimate, its residual norm, and the largest difference from
    the Gauss-Newton estimate in the identifiable part (the structural direction removed)."""

    phi: np.ndarray
    residual_norm: float
    difference: float


def least_squares_check(Q, y_measured, phi_nom, setup: Setup, phi_estimate) -> LeastSquaresCheck:
    """A second algorithm for (5): scipy's least_squares from phi_nom, compared with phi_estimate."""
    Q, y, phi_nom, _ = _inputs(Q, y_measured, phi_nom, setup, RCOND)
    phi_estimate = _phi(phi_estimate, setup, "phi_estimate")
    W = _weights(setup, Q.shape[0])
    lower = np.full(setup.size, -np.inf)
    lower[:setup.n] = 1e-9
    sol = least_squares(lambda x: W * _dp(Q, y, x, setup), phi_nom, jac="2-point", method="trf",
                        bounds=(lower, np.inf), xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    diff = identifiable_part(sol.x - phi_estimate, setup)
    return LeastSquaresCheck(sol.x, float(np.linalg.norm(sol.fun)), float(np.abs(diff).max()))


# -------------------------------------------------------------------------------------------------
# Everything a variant asks, and its verification
# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Solution:
    """A variant's answers: the first step (4) (Dp, Phi, Dphi, corrected phi, residuals), the Gauss-Newton
    estimate (5) and the identifiability of the data at phi_nom."""

    step: Step
    calibration: Calibration
    identifiability: Identifiability


def solve(Q, y_measured, phi_nom, setup: Setup, rcond: float = RCOND) -> Solution:
    """Eqs. (3)-(5) on one data set, and the identifiability of the stacked Phi at phi_nom."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    return Solution(_step(Q, y, phi_nom, setup, rcond), _gauss_newton(Q, y, phi_nom, setup, rcond, TOL, MAX_ITER),
                    identifiability(Q, phi_nom, setup, rcond))


@dataclass(frozen=True)
class Verification:
    """The measured errors of a solution: Phi vs finite differences, the step vs gelsy, the estimate vs
    scipy's least_squares (identifiable part), and, when phi_true is given, the estimate's identifiable error."""

    jacobian_error: float
    step_error: float
    least_squares: LeastSquaresCheck
    true_error: float | None
    seconds: float


def verify(Q, y_measured, phi_nom, setup: Setup, solution: Solution, phi_true=None) -> Verification:
    """The independent checks of ``solve``'s answers, with the time they took."""
    start = time.perf_counter()
    Q = _configurations(Q, setup)
    jac = jacobian_error(Q, phi_nom, setup)
    st = step_error(solution.step, setup)
    ls = least_squares_check(Q, y_measured, phi_nom, setup, solution.calibration.phi)
    true = None
    if phi_true is not None:
        true = float(np.abs(identifiable_part(solution.calibration.phi - _phi(phi_true, setup, "phi_true"), setup)).max())
    return Verification(jac, st, ls, true, time.perf_counter() - start)


# -------------------------------------------------------------------------------------------------
# Typical mistakes
# -------------------------------------------------------------------------------------------------
def mistake_lengths_only(Q, y_measured, phi_nom, setup: Setup, rcond: float = RCOND) -> Step:
    """Phi without the offset columns (lengths only): Dphi_a = Phi_a# Dp with Phi_a = the columns dp/da_i,
    every other entry of Dphi = 0 (offsets and base kept at their nominal values)."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    return _step(Q, y, phi_nom, setup, rcond, columns=range(setup.n))


def mistake_sign_flipped(Q, y_measured, phi_nom, setup: Setup, rcond: float = RCOND) -> Step:
    """Dp with the sign flipped: Dphi = Phi# (y(q; phi_nom) - y_measured) = -Phi# Dp (weighted as in (6))."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    right = _step(Q, y, phi_nom, setup, rcond)
    phi = phi_nom - right.Dphi
    W = _weights(setup, Q.shape[0])
    after = float(np.linalg.norm(W * _dp(Q, y, phi, setup))) if (phi[:setup.n] > 0).all() else math.inf
    return Step(-right.Dp, right.Phi, -right.Dphi, phi, right.rank, right.residual_before, after)


def mistake_transpose(Q, y_measured, phi_nom, setup: Setup) -> Step:
    """The transpose instead of the pseudoinverse: Dphi = Phi^T Dp ((W Phi)^T (W Dp) weighted), phi = phi_nom + Dphi."""
    Q, y, phi_nom, _ = _inputs(Q, y_measured, phi_nom, setup, RCOND)
    W = _weights(setup, Q.shape[0])
    Dp = _dp(Q, y, phi_nom, setup)
    Phi = _jacobians(Q, phi_nom, setup).reshape(-1, setup.size)
    Dphi = (W[:, None] * Phi).T @ (W * Dp)
    phi = phi_nom + Dphi
    after = float(np.linalg.norm(W * _dp(Q, y, phi, setup))) if (phi[:setup.n] > 0).all() else math.inf
    return Step(Dp, Phi, Dphi, phi, int(np.linalg.matrix_rank(Phi)), float(np.linalg.norm(W * Dp)), after)


def mistake_single_configuration(Q, y_measured, phi_nom, setup: Setup, k: int = 0, rcond: float = RCOND) -> Step:
    """The step from one configuration only: Dphi = Phi(q^(k); phi_nom)# Dp^(k) (minimum norm: r equations for
    P unknowns), k 0-based. Dp and Phi are that configuration's; the residual norms are over all the data."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    k = checks.count(k, "k", 0)
    if k >= Q.shape[0]:
        raise ValueError(f"k must be < {Q.shape[0]} (the number of configurations), got {k}")
    one = _step(Q[k:k + 1], y[k:k + 1], phi_nom, setup, rcond)
    W = _weights(setup, Q.shape[0])
    after = float(np.linalg.norm(W * _dp(Q, y, one.phi, setup))) if (one.phi[:setup.n] > 0).all() else math.inf
    return Step(one.Dp, one.Phi, one.Dphi, one.phi, one.rank, float(np.linalg.norm(W * _dp(Q, y, phi_nom, setup))), after)


def mistake_unweighted(Q, y_measured, phi_nom, setup: Setup, rcond: float = RCOND) -> Step:
    """Position [m] and angle [rad] rows stacked without weights: Dphi = Phi# Dp, i.e. (6) with w = 1 whatever
    the stated weight (equal to the right step only when the setup's angle_weight is 1, or no angle is measured)."""
    Q, y, phi_nom, rcond = _inputs(Q, y_measured, phi_nom, setup, rcond)
    return _step(Q, y, phi_nom, setup, rcond, w=1.0)


def mistake_rank_is_parameter_count(setup: Setup) -> int:
    """The rank of Phi taken as the number of parameters: rank = P (every parameter declared identifiable)."""
    if not isinstance(setup, Setup):
        raise ValueError(f"setup must be a Setup, got {setup!r}")
    return setup.size


MISTAKES = {
    "lengths_only": mistake_lengths_only,
    "sign_flipped": mistake_sign_flipped,
    "transpose": mistake_transpose,
    "single_configuration": mistake_single_configuration,
    "unweighted": mistake_unweighted,
}
