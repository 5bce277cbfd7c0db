"""Input checks shared by the robot and control layers: one way to refuse bad input.

Every check returns the value it accepted (as a float, a float array or the sympy object) or raises
a ``ValueError`` whose message starts with the name of the input, so that a NaN, an infinity, a
negative mass or a vector of the wrong length is reported where it enters, never passed on as a
silent NaN.

Numeric checks: ``finite_number``, ``positive``, ``nonnegative``, ``count`` (an integer >= a
minimum), ``finite_vector`` (n finite entries), ``positive_vector``, ``finite_array`` (any shape),
``parameter_values`` (a dict by symbol or a sequence, in a given order).

Symbolic checks (sympy data, e.g. the DH table or a link's inertia): a symbolic entry cannot be
checked numerically, so only what is decided is checked: a number entry must be finite and in
range, and a symbol whose assumptions contradict the requirement (``negative=True`` for a mass) is
refused. ``finite_expr``, ``positive_expr``, ``nonnegative_expr``, ``inertia_tensor``.

Physical limits of a link's mass m: m >= 0, and m = 0 is a real link. Published robot data gives
massless links: the Robotics Toolbox's Puma 560 (Corke's parameters) has link 1 with m = 0 and
I = diag(0, 0.35, 0), its mass carried by the base and only its inertia about the joint axis
mattering. A massless link contributes 1/2 w^T I w to the kinetic energy and nothing to gravity;
its centre-of-mass offset multiplies m everywhere (m |v_c|^2, m g^T r_c), so it has no effect.
Pinocchio and the toolbox accept such links. A negative mass is refused: it has no physical meaning
and would make M(q) indefinite.

Physical limits of an inertia tensor I (about the centre of mass): it is symmetric and positive
semidefinite. Semidefinite, not definite, because a point mass (I = 0) and a thin rod
(diag(0, I, I)) are standard idealizations. The triangle inequality of the principal moments
(I_1 + I_2 >= I_3) holds for every real body, but it is not required here: the planar models of
this book write diag(0, 0, I_z), which breaks it while being right for motion in the plane.
"""
from __future__ import annotations

import math
import numbers
from typing import Sequence

import numpy as np
import sympy as sp


def _as_float(x, name: str) -> float:
    if isinstance(x, (bool, np.bool_)):
        raise ValueError(f"{name} must be a number, got {x!r}")
    try:
        return float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {x!r}") from None


def finite_number(x, name: str) -> float:
    """x as a float; a ValueError naming it when x is not a number, NaN or infinite."""
    value = _as_float(x, name)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {x!r}")
    return value


def positive(x, name: str) -> float:
    """x as a float, finite and > 0."""
    value = finite_number(x, name)
    if not value > 0:
        raise ValueError(f"{name} must be > 0, got {x!r}")
    return value


def nonnegative(x, name: str) -> float:
    """x as a float, finite and >= 0."""
    value = finite_number(x, name)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {x!r}")
    return value


def count(x, name: str, minimum: int = 1) -> int:
    """x as an int >= ``minimum`` (an integer-valued float such as 4.0 is accepted)."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real) or not math.isfinite(x) or int(x) != x:
        raise ValueError(f"{name} must be an integer, got {x!r}")
    if int(x) < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {x!r}")
    return int(x)


def finite_array(x, name: str, shape: tuple | None = None) -> np.ndarray:
    """x as a float array of every entry finite (and of ``shape``, when given)."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers, got {x!r}") from None
    if shape is not None and a.shape != tuple(shape):
        raise ValueError(f"{name} must have shape {tuple(shape)}, got {a.shape}")
    if not np.isfinite(a).all():  # the method: a third of the time of np.all (this runs in slider loops)
        raise ValueError(f"{name} must be finite, got {a}")
    return a


def finite_vector(x, n: int | None, name: str) -> np.ndarray:
    """x as a flat float vector of n finite entries (any length when n is None)."""
    try:
        v = np.asarray(x, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers, got {x!r}") from None
    if n is not None and v.shape != (n,):
        raise ValueError(f"{name} must have {n} entries, got {v.size}")
    if not np.isfinite(v).all():
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def positive_vector(x, n: int, name: str) -> np.ndarray:
    """n entries, every one finite and > 0 (e.g. the diagonal of a positive definite gain); a scalar is repeated n times."""
    v = finite_vector(np.broadcast_to(np.asarray(x, dtype=float), (n,)) if np.ndim(x) == 0 else x, n, name)
    if (v <= 0).any():
        raise ValueError(f"{name} must be > 0 in every entry, got {v}")
    return v


def parameter_values(params: Sequence, values, name: str = "values") -> list[float]:
    """The values of ``params`` in their order, from a dict {symbol: number} or a sequence; every one finite."""
    params = tuple(params)
    if values is None:
        raise ValueError(f"{name}: values are needed for the parameters {params}")
    if isinstance(values, dict):
        missing = [p for p in params if p not in values]
        if missing:
            raise ValueError(f"{name}: missing parameter values for {missing}")
        values = [values[p] for p in params]
    values = list(values) if not isinstance(values, np.ndarray) else list(values.reshape(-1))
    if len(values) != len(params):
        raise ValueError(f"{name}: expected {len(params)} parameter values, got {len(values)}")
    try:  # the common case in one step (this runs on every numeric call of a model)
        out = [float(v) for v in values if not isinstance(v, (bool, np.bool_))]
    except (TypeError, ValueError):
        out = []
    if len(out) == len(values) and all(map(math.isfinite, out)):
        return out
    return [finite_number(v, f"{name}[{p}]") for p, v in zip(params, values)]


# -------------------------------------------------------------------------------------------------
# Symbolic data: check what a number or an assumption decides
# -------------------------------------------------------------------------------------------------
def finite_expr(x, name: str) -> sp.Expr:
    """x as a sympy expression; a number must be finite (no nan, oo, zoo)."""
    try:
        expr = sp.sympify(x)
    except (sp.SympifyError, TypeError):
        raise ValueError(f"{name} must be a number or a sympy expression, got {x!r}") from None
    if expr.has(sp.nan, sp.oo, -sp.oo, sp.zoo) or (expr.is_number and expr.is_finite is False):
        raise ValueError(f"{name} must be finite, got {expr}")
    if expr.is_number and expr.is_real is False:
        raise ValueError(f"{name} must be real, got {expr}")
    return expr


def expr_vector(x, n: int, name: str) -> sp.Matrix:
    """x as an n x 1 sympy matrix whose number entries are finite."""
    try:
        v = sp.Matrix(x)
    except (TypeError, ValueError, sp.SympifyError):
        raise ValueError(f"{name} must be a {n}-vector, got {x!r}") from None
    if v.shape != (n, 1):
        raise ValueError(f"{name} must be a {n}-vector, got shape {v.shape}")
    for i, entry in enumerate(v):
        finite_expr(entry, f"{name}[{i + 1}]")
    return v


def positive_expr(x, name: str) -> sp.Expr:
    """x > 0 where it can be decided: a number must be > 0; a symbol known to be <= 0 is refused."""
    expr = finite_expr(x, name)
    if expr.is_positive is False:
        raise ValueError(f"{name} must be > 0, got {expr}")
    return expr


def nonnegative_expr(x, name: str) -> sp.Expr:
    """x >= 0 where it can be decided: a number must be >= 0; a symbol known to be < 0 is refused."""
    expr = finite_expr(x, name)
    if expr.is_nonnegative is False:
        raise ValueError(f"{name} must be >= 0, got {expr}")
    return expr


def inertia_tensor(I, name: str = "I_c") -> sp.Matrix:
    """A 3x3 inertia tensor: symmetric, number entries finite, diagonal not negative, and positive
    semidefinite when every entry is a number (see the module docstring for why not definite)."""
    try:
        I = sp.Matrix(I)
    except (TypeError, ValueError, sp.SympifyError):
        raise ValueError(f"{name} must be a 3x3 matrix, got {I!r}") from None
    if I.shape != (3, 3):
        raise ValueError(f"{name} must be 3x3, got shape {I.shape}")
    for (i, k), entry in np.ndenumerate(np.array(I.tolist(), dtype=object)):
        finite_expr(entry, f"{name}[{i + 1},{k + 1}]")
    if (I - I.T).applyfunc(sp.expand) != sp.zeros(3, 3):
        raise ValueError(f"{name} must be symmetric, got {I.tolist()}")
    for i in range(3):
        if I[i, i].is_negative:
            raise ValueError(f"{name}[{i + 1},{i + 1}] is a moment of inertia and must be >= 0, got {I[i, i]}")
    if not I.free_symbols:
        A = np.array(I.tolist(), dtype=float)
        lowest = np.linalg.eigvalsh(A)[0]
        if lowest < -1e-12 * max(1.0, np.abs(A).max()):
            raise ValueError(f"{name} must be positive semidefinite, but it has the eigenvalue {lowest:.3g}: {A.tolist()}")
    return I
