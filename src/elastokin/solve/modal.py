"""Natural frequencies of the instantaneous structure (paper (16)).

(K_q − ω² M_q) A = 0 is solved in its inverted, diagonally scaled form

    (M̃ − μ K̃) y = 0,   K̃ = D K D,  M̃ = D M D,  D = diag(K)^(-1/2),  μ = 1/ω²,  A = D y,

for the largest μ. The direct form loses the lowest eigenvalues to round-off of the highest
(absolute error ≈ ε λ_max, and λ_max/λ_1 exceeds 10⁸ for fine hermite5 meshes); the inverted form
gets the wanted ones to relative accuracy ε. The structure is clamped, so K must be positive
definite: a Cholesky failure of K̃ or a non-positive μ means a singular configuration, which is an
error, never a silently dropped mode.

Two solvers of the same scaled, inverted pencil:

* dense (LAPACK ``eigh``: the whole spectrum of a small block, the subset of the largest μ
  of a larger one, :data:`WHOLE_SPECTRUM_UP_TO`): cubic in n, fastest for small n. The
  pencil is first split into the blocks that no entry of K or M couples (the connected parts of
  its sparsity graph), each solved alone: the links' torsion does not couple to the platform
  (the spherical joint carries no torque), so the reference model's 171 DOF are one block of
  131 and five of 8, solved as the 131 and the 40 of the five (the largest costs
  (131/171)³ ≈ 0.45 of the whole). The split is exact: the merged spectrum is the whole one;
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
                        where: str = "", blocks: UncoupledBlocks | None = None):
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
    blocks : UncoupledBlocks, optional
        The uncoupled blocks of the dense solver, kept from one call to the next (the
        poses of a path share them): checked against these matrices, found anew where they
        do not hold.

    Raises
    ------
    SingularConfigurationError
        If K is not positive definite (a mechanism, a rigid-body mode) or M is not.
    """
    n = K.shape[0]
    if not 1 <= n_modes <= n:
        raise ValueError(f"n_modes: expected 1…{n} (the number of DOF), got {n_modes!r}")
    prefix = f"{where}: " if where else ""
    banded = isinstance(K, BandedArrow) and isinstance(M, BandedArrow)
    sparse = banded and n > DENSE_LIMIT and n_modes < n // 4
    if not banded:
        K, M = (A.to_dense() if isinstance(A, (ArrowMatrix, BandedArrow)) else A for A in (K, M))
    k_diag = K.diagonal() if banded else np.diag(K)
    if np.any(k_diag <= 0):
        raise SingularConfigurationError(f"{prefix}the stiffness matrix has a non-positive "
                                         "diagonal entry: a DOF is not held (singular "
                                         "configuration)")
    d = 1.0 / np.sqrt(k_diag)
    try:
        if sparse:
            mu, y = _largest_mu_sparse(K, M, d, n_modes)
        else:
            parts = (UncoupledBlocks() if blocks is None else blocks).of(K, M)
            mu, y = _largest_mu_dense(K, M, d, n_modes, parts, vectors=modes)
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


class UncoupledBlocks:
    """The blocks of DOF that no entry of (K, M) couples (:func:`_uncoupled_blocks`), found
    once and then only checked: the matrices of the poses of one path share their pattern, and
    checking that no entry couples two blocks costs a tenth of finding the blocks (on banded
    matrices, a compiled pass over their storage)."""

    def __init__(self):
        self.blocks: list[np.ndarray] | None = None
        self._label: np.ndarray | None = None
        self._between: np.ndarray | None = None

    def of(self, K, M) -> list[np.ndarray]:
        """The blocks of (K, M), dense or both BandedArrow: the kept ones if no entry couples
        them here."""
        label = self._label
        if (label is None or label.size != K.shape[0] or self._couples(K)
                or self._couples(M)):
            K, M = (A.to_dense() if isinstance(A, BandedArrow) else A for A in (K, M))
            self.blocks = _uncoupled_blocks(K, M)
            label = np.empty(K.shape[0], dtype=np.int64)
            for b, idx in enumerate(self.blocks):
                label[idx] = b
            self._label, self._between = label, None
        return self.blocks

    def _couples(self, A) -> bool:
        if isinstance(A, BandedArrow):
            return A.couples(self._label)
        if self._between is None or self._between.shape != A.shape:
            self._between = self._label[:, None] != self._label[None, :]
        return bool(np.count_nonzero(A[self._between]))


def _largest_mu_dense(K, M, d, n_modes, blocks, vectors=True):
    """The n_modes largest μ of (M̃ − μ K̃) y = 0, descending, and their y (None unless
    ``vectors``); dense LAPACK (``sygv`` or ``sygvx``), the scaled copies overwritten in place.

    On one BLAS thread up to :data:`DENSE_LIMIT` DOF: a second thread makes ``eigh`` of the
    reference model's 171 DOF three times slower (measured 1.7 ms against 5.0 ms; from about
    400 DOF two threads pay)."""
    n = K.shape[0]
    threads = (_blas_threads().limit(limits=1, user_api="blas") if n <= DENSE_LIMIT
               else nullcontext())
    with threads:
        return _largest_mu_eigh(K, M, d, n_modes, blocks, vectors)


def _largest_mu_eigh(K, M, d, n_modes, blocks, vectors):
    if len(blocks) == 1:
        return _largest_mu_block(*_scaled_block(K, M, d, blocks[0]), n_modes, vectors)
    mus, ys = [], []
    for idx in blocks:
        mu, y = _largest_mu_block(*_scaled_block(K, M, d, idx), min(n_modes, idx.size),
                                  vectors)
        mus.append(mu)
        if vectors:
            full = np.zeros((K.shape[0], mu.size))
            full[idx] = y
            ys.append(full)
    mu = np.concatenate(mus)
    order = np.argsort(-mu, kind="stable")[:n_modes]
    return mu[order], (np.concatenate(ys, axis=1)[:, order] if vectors else None)


def _scaled_block(K, M, d, idx) -> tuple[np.ndarray, np.ndarray]:
    """(K̃, M̃) on the DOF ``idx`` (ascending), dense and in Fortran order (LAPACK's, so it
    takes them without a copy): from the band storage of BandedArrow matrices directly
    (forming the whole dense matrices, then the blocks, took longer than the eigensolver),
    else from the dense ones. The lower triangle, which LAPACK reads, is d_i A_ij d_j in that
    order either way."""
    if isinstance(K, BandedArrow):
        # exactly symmetric: the transpose is the same matrix in Fortran order
        return K.scaled_block(d, idx).T, M.scaled_block(d, idx).T
    sub, di = np.ix_(idx, idx), d[idx]
    return (np.asfortranarray(di[:, None] * K[sub] * di),
            np.asfortranarray(di[:, None] * M[sub] * di))


def _uncoupled_blocks(K, M) -> list[np.ndarray]:
    """The DOF of the largest part of (K, M) that no entry couples to the rest, and those of
    all the other parts together (one solve for the small ones costs less than one each); one
    block if nothing is uncoupled. The parts are the connected components of the graph of the
    nonzero entries."""
    from scipy.sparse.csgraph import connected_components

    n_parts, part = connected_components((K != 0) | (M != 0), directed=False)
    if n_parts == 1:
        return [np.arange(K.shape[0])]
    largest = np.argmax(np.bincount(part))
    return [np.flatnonzero(part == largest), np.flatnonzero(part != largest)]


#: Up to this many DOF the eigenvalues of a block, without vectors, come from its whole
#: spectrum (LAPACK ``sygv``), above it from the subset of the largest (``sygvx``): on a small
#: block choosing the subset costs more than the eigenvalues it skips (one BLAS thread,
#: 10 of n: 40 DOF 0.14 ms against 0.23 ms, 131 DOF 0.97 against 1.11 ms, 250 DOF 4.4 against
#: 4.1 ms; measured). Both give the same μ to a few ε relative.
WHOLE_SPECTRUM_UP_TO = 170


def _largest_mu_block(K_s, M_s, n_modes, vectors):
    """The largest μ of the scaled pencil of one block (overwritten), LAPACK ``sygv`` or
    ``sygvx`` (:data:`WHOLE_SPECTRUM_UP_TO`)."""
    n = K_s.shape[0]
    subset = [n - n_modes, n - 1]
    if not vectors:
        if n <= WHOLE_SPECTRUM_UP_TO:
            mu = scipy.linalg.eigh(M_s, K_s, eigvals_only=True, driver="gv",
                                   overwrite_a=True, overwrite_b=True)[n - n_modes:]
        else:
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
