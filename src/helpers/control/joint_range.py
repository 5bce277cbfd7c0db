"""The joint-range objective: keep the joints near the middle of their ranges.

For ranges [q_m,i, q_M,i], i = 1..N, with midpoints qbar_i = (q_m,i + q_M,i)/2,

    H(q)      = 1/(2N) sum_i ((q_i - qbar_i) / (q_M,i - q_m,i))^2
    grad H(q) = (dH/dq)^T = 1/N ((q_i - qbar_i) / (q_M,i - q_m,i)^2)_i

H = 0 at mid-range and H = 1/(8N) per joint sitting at a limit. The ranges are data
(``JointRanges``); the exam's own ranges are
exam data (``helpers.exams.june2024.ex2.EXAM_RANGES``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from helpers.robots.checks import finite_vector


@dataclass(frozen=True)
class JointRanges:
    """Joint ranges q_min <= q <= q_max, one pair per joint."""

    q_min: tuple
    q_max: tuple

    def __post_init__(self):
        q_min, q_max = finite_vector(self.q_min, None, "q_min"), finite_vector(self.q_max, None, "q_max")
        if q_min.shape != q_max.shape:
            raise ValueError(f"q_min, q_max: {q_min.size} lower limits but {q_max.size} upper limits")
        if np.any(q_max <= q_min):
            bad = np.flatnonzero(q_max <= q_min) + 1
            raise ValueError(f"every range needs q_max > q_min; not so for joint(s) {bad.tolist()}")
        object.__setattr__(self, "q_min", tuple(q_min))
        object.__setattr__(self, "q_max", tuple(q_max))

    @property
    def N(self) -> int:
        return len(self.q_min)

    @property
    def q_mid(self) -> np.ndarray:
        """The midpoints qbar_i = (q_m,i + q_M,i)/2."""
        return (np.array(self.q_min) + np.array(self.q_max)) / 2

    @property
    def width(self) -> np.ndarray:
        """The range widths q_M,i - q_m,i."""
        return np.array(self.q_max) - np.array(self.q_min)

    def _check(self, q) -> np.ndarray:
        return finite_vector(q, self.N, "q")

    def H(self, q) -> float:
        """H(q) = 1/(2N) sum ((q_i - qbar_i)/(q_M,i - q_m,i))^2."""
        u = (self._check(q) - self.q_mid) / self.width
        return float(u @ u / (2 * self.N))

    def grad_H(self, q) -> np.ndarray:
        """grad H(q) = 1/N (q_i - qbar_i)/(q_M,i - q_m,i)^2, shape (N,)."""
        return (self._check(q) - self.q_mid) / self.width**2 / self.N
