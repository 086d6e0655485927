"""Sparse symmetric positive-definite factorisations behind one small interface.

``factorize(a, method)`` returns a callable ``solve(b)`` for ``b`` of shape (n,) or (n, k).
Methods: ``"pardiso"`` (MKL PARDISO through pypardiso, SPD mode, METIS-type ordering; fast and
predictable), ``"superlu"`` (scipy SuperLU with the symmetric ``MMD_AT_PLUS_A`` ordering; no
extra dependency) and ``"auto"`` (pardiso when importable, else superlu).
"""
from __future__ import annotations

import ctypes
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

Solve = Callable[[np.ndarray], np.ndarray]
METHODS = ("auto", "pardiso", "superlu")


def pardiso_available() -> bool:
    try:
        import pypardiso  # noqa: F401
    except Exception:  # ImportError, or MKL runtime missing
        return False
    return True


def resolve_method(method: str) -> str:
    if method not in METHODS:
        raise ValueError(f"solver {method!r}: expected one of {', '.join(METHODS)}")
    if method == "auto":
        return "pardiso" if pardiso_available() else "superlu"
    return method


def factorize(a: sp.spmatrix, method: str = "auto") -> Solve:
    """Factorise the SPD matrix ``a`` once; return ``solve(b)``."""
    method = resolve_method(method)
    if method == "pardiso":
        return _PardisoSPD(a)
    lu = spla.splu(sp.csc_matrix(a), permc_spec="MMD_AT_PLUS_A",
                   options={"SymmetricMode": True}, diag_pivot_thresh=0.0)
    return lu.solve


class _PardisoSPD:
    """PARDISO, real symmetric positive definite (mtype 2); factor once, solve many times.

    Uses pypardiso's loaded MKL handle but keeps the 1-based index arrays, so a solve costs
    only the triangular solves (pypardiso's public ``solve`` re-checks the matrix each call)."""

    def __init__(self, a: sp.spmatrix):
        from pypardiso import PyPardisoSolver

        upper = sp.triu(sp.csr_matrix(a), format="csr")
        upper.sort_indices()
        upper.data = np.ascontiguousarray(upper.data, dtype=np.float64)
        self._a = upper
        self._ia = (upper.indptr + 1).astype(np.int32)
        self._ja = (upper.indices + 1).astype(np.int32)
        self._s = PyPardisoSolver(mtype=2)
        self._s.set_iparm(12, 0)
        self._call(12, np.zeros((upper.shape[0], 1)))

    def __call__(self, b: np.ndarray) -> np.ndarray:
        b = np.asarray(b, dtype=np.float64)
        rhs = np.asfortranarray(b.reshape(b.shape[0], -1))
        x = self._call(33, rhs)
        return x.reshape(b.shape)

    def _call(self, phase: int, b: np.ndarray) -> np.ndarray:
        s = self._s
        x = np.zeros_like(b, order="F")
        err = ctypes.c_int32(0)
        i32 = ctypes.POINTER(ctypes.c_int32)
        f64 = ctypes.POINTER(ctypes.c_double)
        s._mkl_pardiso(s.pt.ctypes.data_as(ctypes.POINTER(s._pt_type[0])),
                       ctypes.byref(ctypes.c_int32(1)), ctypes.byref(ctypes.c_int32(1)),
                       ctypes.byref(ctypes.c_int32(2)), ctypes.byref(ctypes.c_int32(phase)),
                       ctypes.byref(ctypes.c_int32(self._a.shape[0])),
                       self._a.data.ctypes.data_as(f64), self._ia.ctypes.data_as(i32),
                       self._ja.ctypes.data_as(i32), s.perm.ctypes.data_as(i32),
                       ctypes.byref(ctypes.c_int32(b.shape[1])), s.iparm.ctypes.data_as(i32),
                       ctypes.byref(ctypes.c_int32(0)), b.ctypes.data_as(f64),
                       x.ctypes.data_as(f64), ctypes.byref(err))
        if err.value != 0:
            raise RuntimeError(f"PARDISO error {err.value} in phase {phase} "
                               "(-4: zero pivot, matrix not positive definite)")
        return np.ascontiguousarray(x)

    def __del__(self):
        try:
            self._call(-1, np.zeros((self._a.shape[0], 1)))
        except Exception:
            pass
