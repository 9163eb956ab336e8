"""Natural frequencies of the instantaneous structure (paper (16)).

(K_q − ω² M_q) A = 0 is solved in its inverted, diagonally scaled form

    (M̃ − μ K̃) y = 0,   K̃ = D K D,  M̃ = D M D,  D = diag(K)^(-1/2),  μ = 1/ω²,  A = D y,

for the largest μ. The direct form loses the lowest eigenvalues to round-off of the highest
(absolute error ≈ ε λ_max, and λ_max/λ_1 exceeds 10⁸ for fine hermite5 meshes); the inverted form
gets the wanted ones to relative accuracy ε. The structure is clamped, so K must be positive
definite: a Cholesky failure of K̃ or a non-positive μ means a singular configuration, which is an
error, never a silently dropped mode.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from .errors import SingularConfigurationError


def natural_frequencies(K: np.ndarray, M: np.ndarray, n_modes: int, *, modes: bool = False,
                        where: str = ""):
    """Lowest ``n_modes`` natural frequencies, Hz, of the pencil (K, M).

    Parameters
    ----------
    K, M : ndarray (n, n)
        Symmetric stiffness and mass matrices (consistent SI units, e.g. N/m and kg).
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
    k_diag = np.diag(K)
    if np.any(k_diag <= 0):
        raise SingularConfigurationError(f"{prefix}the stiffness matrix has a non-positive "
                                         "diagonal entry: a DOF is not held (singular "
                                         "configuration)")
    d = 1.0 / np.sqrt(k_diag)
    K_s, M_s = d[:, None] * K * d, d[:, None] * M * d
    try:
        mu, y = scipy.linalg.eigh(M_s, K_s, subset_by_index=[n - n_modes, n - 1])
    except np.linalg.LinAlgError:
        raise SingularConfigurationError(
            f"{prefix}the stiffness matrix is not positive definite: the structure has a "
            "mechanism or rigid-body mode (singular configuration)") from None
    mu, y = mu[::-1], y[:, ::-1]
    if mu[-1] <= 0:
        raise SingularConfigurationError(f"{prefix}the mass matrix is not positive definite")
    freq = 1.0 / (2 * np.pi * np.sqrt(mu))
    if not modes:
        return freq
    shapes = d[:, None] * y
    shapes /= np.sqrt(np.einsum("im,ij,jm->m", shapes, M, shapes))
    return freq, shapes
