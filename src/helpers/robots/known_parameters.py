"""How many dynamic coefficients a minimal parametrization has when some parameters are known.

``parametrization.minimal_parametrization`` puts every link parameter into rho, so that Y depends
on (q, qdd) only: for the exam's 3R, rho_5 = m3 a2 d_c3. When some parameters are *known* (the DH
lengths a_i, d_i, say), they may stay in the regressor instead, Y = Y(q, qdd; a, d), and the
coefficients rho are a basis of the span of the parameter polynomials p_ikf of

    M_ik(q) = sum_f f(q) p_ikf(unknown; known)

over the field of rational functions of the known parameters. That dimension is the generic rank
of the same construction with the known parameters set to numbers, so

    count_with_known(M, q, unknown, known) = max over a few random rational values v of known of
                                             minimal_parametrization(M|known=v, q, unknown).n_coefficients.

For the exam's 3R both counts are 6; over random draws of the practice family ex1 they differ
in about two draws of five (an RRPR with a1, a3: 10 with the lengths in rho, 7 with them known): the
reading must be fixed by the statement.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from helpers.robots.parametrization import minimal_parametrization


def count_with_known(M: sp.Matrix, q, unknown, known, samples: int = 2, seed: int = 7) -> int:
    """The number of coefficients of a minimal M(q) qdd = Y(q, qdd; known) rho(unknown).

    ``unknown``: the symbols rho is made of; ``known``: those allowed in Y (numbers for the count).
    The generic rank over ``samples`` random rational values of ``known`` (each in [1/2, 3], with
    a denominator up to 97), so that a special value cannot lower it.
    """
    known, unknown = tuple(known), tuple(unknown)
    overlap = set(known) & set(unknown)
    if overlap:
        raise ValueError(f"known and unknown must be disjoint, both hold {sorted(map(str, overlap))}")
    if samples < 1:
        raise ValueError(f"samples must be at least 1, got {samples}")
    if not known:
        return minimal_parametrization(M, q, unknown).n_coefficients
    rng = np.random.default_rng(seed)
    best = 0
    for _ in range(samples):
        values = {s: sp.Rational(int(rng.integers(50, 300)), int(rng.choice([89, 97, 83]))) for s in known}
        best = max(best, minimal_parametrization(sp.Matrix(M).xreplace(values), q, unknown).n_coefficients)
    return best
