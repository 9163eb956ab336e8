"""Block-arrow matrices: a small head block coupled to independent body blocks.

The system matrices of a parallel robot have this shape: the platform's 6 DOF (the head) couple to
every link, while the links' own DOF (the bodies) couple to nothing but the platform::

    [ H    B_1ᵀ  B_2ᵀ  …  ]
    [ B_1  D_1    0    …  ]
    [ B_2   0    D_2   …  ]
    [  ⋮                ⋱ ]

A vector is stored flat, head first, then the bodies one after the other. Solving goes through the
Schur complement of the bodies, batched over the bodies with numpy, so a solve costs the bodies'
factorizations plus one 6 × 6 system instead of one dense factorization of the whole.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import SingularConfigurationError


@dataclass(frozen=True, eq=False)
class ArrowMatrix:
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

    @property
    def n_head(self) -> int:
        return self.head.shape[0]

    @property
    def shape(self) -> tuple[int, int]:
        n = self.n_head + self.body.shape[0] * self.body.shape[1]
        return (n, n)

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(head part, body parts of shape (n_bodies, n, ...)) of a flat vector or matrix."""
        h = self.n_head
        return x[:h], x[h:].reshape(self.body.shape[0], self.body.shape[1], *x.shape[1:])

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        """The product with a flat vector (n,) or with several as columns (n, m)."""
        x0, xb = self.split(x)
        y0 = self.head @ x0 + np.einsum("kni,kn...->i...", self.coupling, xb)
        yb = self.coupling @ x0 + np.einsum("kij,kj...->ki...", self.body, xb)
        return np.concatenate([y0, yb.reshape(-1, *x.shape[1:])])

    def __add__(self, other: "ArrowMatrix") -> "ArrowMatrix":
        return ArrowMatrix(self.head + other.head, self.coupling + other.coupling,
                           self.body + other.body)

    def __mul__(self, scalar: float) -> "ArrowMatrix":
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


def solve(A, b: np.ndarray) -> np.ndarray:
    """Solve A x = b for a dense array or an :class:`ArrowMatrix`."""
    if isinstance(A, ArrowMatrix):
        return A.solve(b)
    try:
        return np.linalg.solve(A, b)
    except np.linalg.LinAlgError as exc:
        raise SingularConfigurationError(f"singular system matrix ({exc})") from None
