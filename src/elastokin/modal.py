"""Natural frequencies of the instantaneous structure (paper (16)).

(K_q − ω² M_q) A = 0, solved as a dense generalized symmetric eigenproblem. The structure is
clamped, so every eigenvalue must be positive: a zero or negative one means a singular
configuration and is an error, never a silently dropped mode.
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
        Symmetric stiffness (N/m …) and mass (kg …) matrices; M positive definite.
    n_modes : int
    modes : bool
        Also return the mode shapes (columns, M-normalised).
    where : str
        Context for error messages, e.g. ``"t = 0.25 s"``.

    Raises
    ------
    SingularConfigurationError
        If M is not positive definite or an eigenvalue is not positive.
    """
    n = K.shape[0]
    if not 1 <= n_modes <= n:
        raise ValueError(f"n_modes: expected 1…{n} (the number of DOF), got {n_modes!r}")
    prefix = f"{where}: " if where else ""
    try:
        lam, vec = scipy.linalg.eigh(K, M, subset_by_index=[0, n_modes - 1], driver="gvx"
                                     if n_modes < n else "gv")
    except np.linalg.LinAlgError:
        raise SingularConfigurationError(f"{prefix}the mass matrix is not positive definite") \
            from None
    # relative to the stiffest scale of the problem: round-off makes a rigid mode ~1e-10 of it
    scale = np.abs(np.diag(K) / np.diag(M)).max()
    if lam[0] <= 1e-10 * scale:
        raise SingularConfigurationError(
            f"{prefix}eigenvalue {lam[0]:.3e} (1/s^2) is not positive: the structure has a "
            "mechanism or rigid-body mode (singular configuration)")
    freq = np.sqrt(lam) / (2 * np.pi)
    return (freq, vec) if modes else freq
