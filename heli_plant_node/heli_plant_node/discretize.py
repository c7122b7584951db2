"""Exact zero-order-hold discretisation of a continuous linear model.

For x' = A x + B u with u held over one sample T, x[k+1] = Ad x[k] + Bd u[k] with
Ad = exp(A T) and Bd = int_0^T exp(A s) ds B. Both come from one matrix exponential of the
augmented matrix [[A, B], [0, 0]] T (Van Loan, 1978), exact to rounding whatever the
conditioning of A (no inverse of A needed, so integrators and rigid-body modes are fine).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm


def zoh(A: np.ndarray, B: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (Ad, Bd) of the zero-order-hold discretisation of (A, B) at sample time T."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = A.shape[0], B.shape[1]
    if A.shape != (n, n) or B.shape[0] != n:
        raise ValueError(f"zoh: A must be square, B must have {n} rows; got {A.shape}, {B.shape}")
    if not (np.isfinite(T) and T > 0):
        raise ValueError(f"zoh: sample time T must be positive and finite, got {T}")
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A * T
    M[:n, n:] = B * T
    E = expm(M)
    return E[:n, :n], E[:n, n:]
