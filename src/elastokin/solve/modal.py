"""Natural frequencies of the instantaneous structure (paper (16)).

(K_q − ω² M_q) A = 0 is solved in its inverted, diagonally scaled form

    (M̃ − μ K̃) y = 0,   K̃ = D K D,  M̃ = D M D,  D = diag(K)^(-1/2),  μ = 1/ω²,  A = D y,

for the largest μ. The direct form loses the lowest eigenvalues to round-off of the highest
(absolute error ≈ ε λ_max, and λ_max/λ_1 exceeds 10⁸ for fine hermite5 meshes); the inverted form
gets the wanted ones to relative accuracy ε. The structure is clamped, so K must be positive
definite: a Cholesky failure of K̃ or a non-positive μ means a singular configuration, which is an
error, never a silently dropped mode.

Two solvers of the same scaled, inverted pencil:

* dense (LAPACK ``eigh`` on the subset of the largest μ): cubic in n, fastest for small n;
* sparse, for the assembler's :class:`~elastokin.fe.arrow.BandedArrow` matrices above
  :data:`DENSE_LIMIT` DOF: shift-invert Lanczos at σ = 0 (ARPACK through
  ``scipy.sparse.linalg.eigsh``), whose operator (K̃ − σ M̃)⁻¹ M̃ = K̃⁻¹ M̃ is the inverted form
  itself. K̃⁻¹ is applied through the banded Cholesky factorization of the block-arrow K̃
  (:mod:`elastokin.fe.kernels`: linear in n, and it refuses a K that is not positive definite), M̃
  through its sparse assembly. ARPACK converges the Ritz values to machine precision relative to
  the largest μ (``tol=0``), so the lowest frequencies keep the dense path's accuracy.
"""

from __future__ import annotations

from contextlib import nullcontext
from functools import cache

import numpy as np
import scipy.linalg

from ..errors import SingularConfigurationError
from ..fe.arrow import ArrowMatrix, BandedArrow

#: Above this many DOF the banded matrices of the assembler go to the sparse solver (the
#: measured crossover of the two solvers for 10 modes is at about 230–260 DOF).
DENSE_LIMIT = 250


def natural_frequencies(K: np.ndarray, M: np.ndarray, n_modes: int, *, modes: bool = False,
                        where: str = ""):
    """Lowest ``n_modes`` natural frequencies, Hz, of the pencil (K, M).

    Parameters
    ----------
    K, M : ndarray (n, n), ArrowMatrix or BandedArrow
        Symmetric stiffness and mass matrices (consistent SI units, e.g. N/m and kg). Banded
        block-arrow matrices (:meth:`~elastokin.fe.system.SystemAssembler.banded_matrices`) of
        more than :data:`DENSE_LIMIT` DOF are solved by sparse shift-invert Lanczos, everything
        else densely.
    n_modes : int
    modes : bool
        Also return the mode shapes as M-normalised columns (n, n_modes).
    where : str
        Context for error messages, e.g. ``"t = 0.25 s"``.

    Raises
    ------
    SingularConfigurationError
        If K is not positive definite (a mechanism, a rigid-body mode) or M is not.
    """
    n = K.shape[0]
    if not 1 <= n_modes <= n:
        raise ValueError(f"n_modes: expected 1…{n} (the number of DOF), got {n_modes!r}")
    prefix = f"{where}: " if where else ""
    sparse = (isinstance(K, BandedArrow) and isinstance(M, BandedArrow) and n > DENSE_LIMIT
              and n_modes < n // 4)
    if not sparse:
        K, M = (A.to_dense() if isinstance(A, (ArrowMatrix, BandedArrow)) else A for A in (K, M))
    k_diag = K.diagonal() if sparse else np.diag(K)
    if np.any(k_diag <= 0):
        raise SingularConfigurationError(f"{prefix}the stiffness matrix has a non-positive "
                                         "diagonal entry: a DOF is not held (singular "
                                         "configuration)")
    d = 1.0 / np.sqrt(k_diag)
    try:
        if sparse:
            mu, y = _largest_mu_sparse(K, M, d, n_modes)
        else:
            mu, y = _largest_mu_dense(K, M, d, n_modes, vectors=modes)
    except (np.linalg.LinAlgError, SingularConfigurationError):
        raise SingularConfigurationError(
            f"{prefix}the stiffness matrix is not positive definite: the structure has a "
            "mechanism or rigid-body mode (singular configuration)") from None
    except _MassNotPositiveDefinite:
        mu = None
    if mu is None or mu[-1] <= 0:
        raise SingularConfigurationError(f"{prefix}the mass matrix is not positive definite")
    freq = 1.0 / (2 * np.pi * np.sqrt(mu))
    if not modes:
        return freq
    shapes = d[:, None] * y
    shapes /= np.sqrt(np.einsum("im,im->m", shapes, M @ shapes))
    return freq, shapes


class _MassNotPositiveDefinite(Exception):
    """Raised by the sparse solver, whose Lanczos vectors are M-orthonormal (M must be PD)."""


@cache
def _blas_threads():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def _largest_mu_dense(K, M, d, n_modes, vectors=True):
    """The n_modes largest μ of (M̃ − μ K̃) y = 0, descending, and their y (None unless
    ``vectors``); dense LAPACK (``sygvx``), the scaled copies overwritten in place.

    On one BLAS thread up to :data:`DENSE_LIMIT` DOF: a second thread makes ``eigh`` of the
    reference model's 171 DOF three times slower (measured 1.7 ms against 5.0 ms; from about
    400 DOF two threads pay)."""
    n = K.shape[0]
    threads = (_blas_threads().limit(limits=1, user_api="blas") if n <= DENSE_LIMIT
               else nullcontext())
    with threads:
        return _largest_mu_eigh(K, M, d, n_modes, vectors)


def _largest_mu_eigh(K, M, d, n_modes, vectors):
    n = K.shape[0]
    K_s, M_s = d[:, None] * K * d, d[:, None] * M * d
    subset = [n - n_modes, n - 1]
    if not vectors:
        mu = scipy.linalg.eigh(M_s, K_s, subset_by_index=subset, eigvals_only=True,
                               overwrite_a=True, overwrite_b=True)
        return mu[::-1], None
    mu, y = scipy.linalg.eigh(M_s, K_s, subset_by_index=subset, overwrite_a=True,
                              overwrite_b=True)
    return mu[::-1], y[:, ::-1]


def _largest_mu_sparse(K: BandedArrow, M: BandedArrow, d, n_modes):
    """The same by shift-invert Lanczos at σ = 0 (see the module notes)."""
    from scipy.sparse.linalg import LinearOperator, eigsh

    n = K.shape[0]
    K_s, M_s = K.scaled(d), M.scaled(d)
    factor = K_s.factor()                      # SingularConfigurationError if not PD
    try:
        M_s.factor()
    except SingularConfigurationError:
        raise _MassNotPositiveDefinite from None
    inverse = LinearOperator((n, n), matvec=factor.solve, dtype=float)
    # a fixed start vector: the same answer at every call
    v0 = np.random.default_rng(0).uniform(0.5, 1.5, n)
    lam, y = eigsh(LinearOperator((n, n), matvec=K_s.__matmul__, dtype=float), k=n_modes,
                   M=M_s.to_sparse(), sigma=0.0, which="LM", OPinv=inverse, v0=v0, tol=0)
    mu = 1.0 / lam
    order = np.argsort(mu)[::-1]
    return mu[order], y[:, order]
