"""Block-arrow matrices: a small head block coupled to independent body blocks.

The system matrices of a parallel robot have this shape: the platform's 6 DOF (the head) couple to
every link, while the links' own DOF (the bodies) couple to nothing but the platform::

    [ H    B_1ᵀ  B_2ᵀ  …  ]
    [ B_1  D_1    0    …  ]
    [ B_2   0    D_2   …  ]
    [  ⋮                ⋱ ]

A vector is stored flat, head first, then the bodies one after the other. Solving goes through the
Schur complement of the bodies, so a solve costs the bodies' factorizations plus one 6 × 6 system
instead of one dense factorization of the whole.

Two storages of the bodies:

* :class:`ArrowMatrix` keeps them dense and solves with numpy, batched over the bodies (a plain
  reference: the cost of a solve is cubic in the body size);
* :class:`BandedArrow` keeps them as band matrices (a link's free DOF couple only within an
  element, so its block has a half-bandwidth of about two nodes' DOF) and factors them with the
  banded Cholesky kernels of :mod:`elastokin.fe.kernels`: linear in the body size, and a matrix
  that is not positive definite is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SingularConfigurationError


class _ArrowLayout:
    """Sizes and vector splitting of a block-arrow matrix, from its head (h, h) and coupling
    (n_bodies, n, h), whatever the storage of its bodies."""

    __slots__ = ()

    @property
    def n_head(self) -> int:
        return self.head.shape[0]

    @property
    def shape(self) -> tuple[int, int]:
        n = self.n_head + self.coupling.shape[0] * self.coupling.shape[1]
        return (n, n)

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(head part, body parts of shape (n_bodies, n, ...)) of a flat vector or matrix."""
        h = self.n_head
        return x[:h], x[h:].reshape(*self.coupling.shape[:2], *x.shape[1:])


@dataclass(frozen=True, eq=False)
class ArrowMatrix(_ArrowLayout):
    """A symmetric block-arrow matrix.

    Attributes
    ----------
    head : ndarray (h, h)
    coupling : ndarray (n_bodies, n, h)
        B_k, the rows of body k against the head's columns.
    body : ndarray (n_bodies, n, n)
        D_k.
    """

    head: np.ndarray
    coupling: np.ndarray
    body: np.ndarray

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        """The product with a flat vector (n,) or with several as columns (n, m)."""
        x0, xb = self.split(x)
        y0 = self.head @ x0 + np.einsum("kni,kn...->i...", self.coupling, xb)
        yb = self.coupling @ x0 + np.einsum("kij,kj...->ki...", self.body, xb)
        return np.concatenate([y0, yb.reshape(-1, *x.shape[1:])])

    def __add__(self, other: ArrowMatrix) -> ArrowMatrix:
        return ArrowMatrix(self.head + other.head, self.coupling + other.coupling,
                           self.body + other.body)

    def __mul__(self, scalar: float) -> ArrowMatrix:
        return ArrowMatrix(scalar * self.head, scalar * self.coupling, scalar * self.body)

    __rmul__ = __mul__

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with self @ x = b, through the Schur complement of the bodies.

        Raises SingularConfigurationError where a block is singular.
        """
        b0, bb = self.split(b)
        try:
            # one batched solve for both the coupling columns and the right-hand side
            y = np.linalg.solve(self.body, np.concatenate([self.coupling, bb[..., None]], axis=2))
            yc, yb = y[..., :-1], y[..., -1]
            schur = self.head - np.einsum("kni,knj->ij", self.coupling, yc)
            x0 = np.linalg.solve(schur, b0 - np.einsum("kni,kn->i", self.coupling, yb))
        except np.linalg.LinAlgError as exc:
            raise SingularConfigurationError(f"singular system matrix ({exc})") from None
        xb = yb - yc @ x0
        return np.concatenate([x0, xb.ravel()])

    def to_dense(self) -> np.ndarray:
        """The full matrix."""
        h, (k, n, _) = self.n_head, self.body.shape
        A = np.zeros(self.shape)
        A[:h, :h] = self.head
        for i in range(k):
            rows = slice(h + i * n, h + (i + 1) * n)
            A[rows, :h] = self.coupling[i]
            A[:h, rows] = self.coupling[i].T
            A[rows, rows] = self.body[i]
        return A


def _lower_band_indices(n: int, w: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(i, d, valid) of the band storage (n, w + 1): entry band[i, d] is A[i + d, i] where valid."""
    i = np.repeat(np.arange(n)[:, None], w + 1, axis=1)
    d = np.repeat(np.arange(w + 1)[None, :], n, axis=0)
    return i, d, i + d < n


def half_bandwidth(A: np.ndarray) -> int:
    """The half-bandwidth of a matrix or a stack of matrices (..., n, n): the largest |i − j|
    of a non-zero entry."""
    A = np.asarray(A)
    i, j = np.nonzero(np.any(A != 0, axis=tuple(range(A.ndim - 2))) if A.ndim > 2 else A != 0)
    return int(np.max(np.abs(i - j), initial=0))


def lower_band(A: np.ndarray, w: int | None = None) -> np.ndarray:
    """The band storage (..., n, w + 1) of symmetric matrices A (..., n, n), ``band[..., i, d] =
    A[..., i + d, i]`` (see :mod:`elastokin.fe.kernels`); by default w = :func:`half_bandwidth`."""
    A = np.asarray(A, float)
    n = A.shape[-1]
    w = half_bandwidth(A) if w is None else w
    i, d, valid = _lower_band_indices(n, w)
    return np.where(valid, A[..., np.minimum(i + d, n - 1), i], 0.0)


class BandedArrow(_ArrowLayout):
    """A symmetric block-arrow matrix whose bodies are band matrices.

    Attributes
    ----------
    head : ndarray (h, h)
    coupling : ndarray (n_bodies, n, h)
        B_k, the rows of body k against the head's columns.
    band : ndarray (n_bodies, n, w + 1)
        The lower band of each body, ``band[k, i, d] = D_k[i + d, i]`` (zero where
        i + d ≥ n); see :mod:`elastokin.fe.kernels`.

    Products, solves and factorizations go through the compiled kernels of
    :mod:`elastokin.fe.kernels`; solving refuses a matrix that is not positive definite.
    """

    __slots__ = ("band", "coupling", "head")

    def __init__(self, head: np.ndarray, coupling: np.ndarray, band: np.ndarray):
        # the kernels take C-contiguous float64 arrays (one compiled specialization); a plain
        # class, not a dataclass: this is built at every step
        self.head = np.ascontiguousarray(head, dtype=float)
        self.coupling = np.ascontiguousarray(coupling, dtype=float)
        self.band = np.ascontiguousarray(band, dtype=float)

    def __repr__(self) -> str:
        k, n, w1 = self.band.shape
        return (f"BandedArrow(head {self.n_head}, {k} bodies of {n} DOF, half-bandwidth "
                f"{w1 - 1})")

    @classmethod
    def from_arrow(cls, A: ArrowMatrix, half_bandwidth: int | None = None) -> BandedArrow:
        """The band storage of an :class:`ArrowMatrix` (its lower triangle; by default the
        narrowest band that holds every non-zero of its bodies)."""
        return cls(A.head, A.coupling, lower_band(A.body, half_bandwidth))

    @property
    def half_bandwidth(self) -> int:
        return self.band.shape[2] - 1

    def diagonal(self) -> np.ndarray:
        """The main diagonal (n,)."""
        return np.concatenate([np.diag(self.head), self.band[:, :, 0].ravel()])

    def scaled(self, d: np.ndarray) -> BandedArrow:
        """diag(d) A diag(d), for a flat vector d (n,)."""
        d0, db = self.split(np.asarray(d, float))
        w = self.half_bandwidth
        n = self.band.shape[1]
        i, dd, valid = _lower_band_indices(n, w)
        partner = np.where(valid, db[:, np.minimum(i + dd, n - 1)], 0.0)    # d of row i + dd
        return BandedArrow(d0[:, None] * self.head * d0, db[:, :, None] * self.coupling * d0,
                           db[:, :, None] * self.band * partner)

    def scaled_block(self, d: np.ndarray, dofs: np.ndarray) -> np.ndarray:
        """The dense block of diag(d) A diag(d) on the flat DOF ``dofs`` (ascending), scattered
        from the band storage without forming the full matrix."""
        from . import kernels

        position = np.full(self.shape[0], -1, dtype=np.int64)
        position[dofs] = np.arange(len(dofs))
        return kernels.arrow_scaled_block(self.head, self.coupling, self.band,
                                          np.ascontiguousarray(d, dtype=float), position,
                                          len(dofs))

    def couples(self, label: np.ndarray) -> bool:
        """Whether a non-zero entry couples two DOF of different ``label`` (n,)."""
        from . import kernels

        return bool(kernels.arrow_couples(self.head, self.coupling, self.band,
                                          np.ascontiguousarray(label, dtype=np.int64)))

    def to_arrow(self) -> ArrowMatrix:
        """The same matrix with dense bodies."""
        k, n, _ = self.band.shape
        i, d, valid = _lower_band_indices(n, self.half_bandwidth)
        body = np.zeros((k, n, n))
        rows, cols = (i + d)[valid], i[valid]
        body[:, rows, cols] = self.band[:, valid]
        body[:, cols, rows] = self.band[:, valid]
        return ArrowMatrix(self.head.copy(), self.coupling.copy(), body)

    def to_dense(self) -> np.ndarray:
        """The full matrix."""
        return self.to_arrow().to_dense()

    def to_sparse(self):
        """The full matrix as a ``scipy.sparse.csr_array``."""
        import scipy.sparse

        h, (k, n, _) = self.n_head, self.band.shape
        i, d, valid = _lower_band_indices(n, self.half_bandwidth)
        offset = h + n * np.arange(k)[:, None]
        lower_r = (offset + (i + d)[valid]).ravel()
        lower_c = (offset + i[valid]).ravel()
        lower_v = self.band[:, valid].ravel()
        off = d[valid] > 0                                    # strictly below the diagonal
        off = np.tile(off, k)
        rc = (offset + np.arange(n)).ravel()
        head_r, head_c = np.nonzero(np.ones((h, h), bool))
        rows = np.concatenate([head_r, lower_r, lower_c[off],
                               np.repeat(rc, h), np.tile(np.arange(h), k * n)])
        cols = np.concatenate([head_c, lower_c, lower_r[off],
                               np.tile(np.arange(h), k * n), np.repeat(rc, h)])
        coupling = self.coupling.reshape(-1)
        vals = np.concatenate([self.head.ravel(), lower_v, lower_v[off], coupling, coupling])
        keep = vals != 0
        return scipy.sparse.csr_array((vals[keep], (rows[keep], cols[keep])), shape=self.shape)

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        """The product with a flat vector (n,) or with several as columns (n, m)."""
        from . import kernels

        x = np.asarray(x, float)
        if x.ndim == 1:
            return kernels.arrow_matvec(self.head, self.coupling, self.band,
                                        np.ascontiguousarray(x))
        return np.stack([self @ column for column in x.T], axis=1)

    def factor(self) -> ArrowCholesky:
        """The Cholesky factorization, for many solves with one matrix.

        Raises SingularConfigurationError where the matrix is not positive definite.
        """
        from . import kernels

        *factors, status = kernels.arrow_factor(self.head, self.coupling, self.band)
        _check(status)
        return ArrowCholesky(*factors)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with self @ x = b (b flat (n,) or columns (n, m)), by the banded Cholesky
        factorization of the bodies and of the Schur complement.

        Raises SingularConfigurationError where the matrix is not positive definite.
        """
        from . import kernels

        b = np.asarray(b, float)
        if b.ndim > 1:
            return self.factor().solve(b)
        x, status = kernels.arrow_factor_solve(self.head, self.coupling, self.band,
                                               np.ascontiguousarray(b))
        _check(status)
        return x


@dataclass(frozen=True, eq=False)
class ArrowCholesky:
    """The factors of a :class:`BandedArrow` (see :func:`elastokin.fe.kernels.arrow_factor`)."""

    L: np.ndarray
    W: np.ndarray
    start: np.ndarray
    S: np.ndarray

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with A x = b, b flat (n,) or columns (n, m)."""
        from . import kernels

        b = np.asarray(b, float)
        if b.ndim > 1:
            return np.stack([self.solve(column) for column in b.T], axis=1)
        return kernels.arrow_solve(self.L, self.W, self.start, self.S, np.ascontiguousarray(b))


def _check(status: int) -> None:
    if status:
        raise SingularConfigurationError(f"the system matrix is not positive definite (pivot "
                                         f"{status - 1}): singular configuration")


def solve(A, b: np.ndarray) -> np.ndarray:
    """Solve A x = b for a dense array, an :class:`ArrowMatrix` or a :class:`BandedArrow`."""
    if isinstance(A, (ArrowMatrix, BandedArrow)):
        return A.solve(b)
    try:
        return np.linalg.solve(A, b)
    except np.linalg.LinAlgError as exc:
        raise SingularConfigurationError(f"singular system matrix ({exc})") from None
