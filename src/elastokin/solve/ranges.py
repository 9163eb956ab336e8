"""The range of double precision, checked at the boundary of a case.

A configuration can be valid key by key and still ask for numbers that double precision cannot
carry: a platform of 1e200 kg, links of density 1e300 kg/m³, a circle run at 1e100 rad/s. The
solver would then meet inf or NaN and either stop inside LAPACK or write a dataset of them.
A quantity above √(largest float) ≈ 1.3e154 overflows when it is squared (the norms, the
energies ½ u̇ᵀMu̇ and ½ uᵀKu, the equation residual), so a case is refused before any work where
its matrices, loads, nominal accelerations, static displacement or static strain energy at the
first instant exceed :data:`RANGE`; a case that passes and still produces inf or NaN is refused
before anything is written (:func:`check_finite_results`). Either error names the case's number
of most extreme magnitude, the likely cause.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import NumericalRangeError, SingularConfigurationError
from ..model.settings import _key

#: The largest magnitude a case's matrices, loads and static state may reach: a little below
#: √(largest float) ≈ 1.3e154, so that their squares and products stay finite.
RANGE = 1e150


def most_extreme_input(settings: dict) -> tuple[str, float] | None:
    """(dotted key, value) of the number in ``settings`` farthest from 1 in magnitude (SI
    units), or None where it holds no non-zero number."""
    best, extreme = None, -1.0
    stack = [((), settings)]
    while stack:
        path, node = stack.pop()
        if isinstance(node, dict | list):
            items = node.items() if isinstance(node, dict) else enumerate(node)
            stack.extend(((*path, k), v) for k, v in items)
        elif isinstance(node, int | float) and not isinstance(node, bool) and node != 0:
            size = abs(math.log10(abs(node)))
            if size > extreme:
                best, extreme = (_key(path), float(node)), size
    return best


def _blame(settings: dict) -> str:
    found = most_extreme_input(settings)
    if found is None:
        return "configuration: its numbers"
    key, value = found
    return f"{key}: {value:g} (the case's number of most extreme magnitude)"


def _peak(*arrays) -> float:
    """The largest magnitude in ``arrays`` (inf where any entry is inf or NaN)."""
    peak = 0.0
    for a in arrays:
        a = np.asarray(a)
        if a.size:
            if not np.isfinite(a).all():
                return math.inf
            peak = max(peak, float(np.abs(a).max()))
    return peak


def check_range(settings: dict, assembler, poses=None, k: int = 0, where: str = "") -> None:
    """Refuse a case whose structure at instant ``k`` holds numbers beyond :data:`RANGE`.

    Parameters
    ----------
    settings : dict
        The case's configuration (``settings`` of :class:`elastokin.model.config.Case`), to
        name the likely cause.
    assembler : elastokin.fe.system.SystemAssembler
        The case's structures along its instants.
    poses : elastokin.model.trajectory.PoseHistory, optional
        The nominal motion; its velocities and accelerations along the whole path are checked
        too (the inertia loads grow with them).
    k : int
        The instant whose matrices, loads and static state are checked.
    where : str
        That instant, for the message (e.g. ``"t = 0 s"``).

    Raises
    ------
    NumericalRangeError
        A quantity exceeds :data:`RANGE` or is not finite.
    """
    M, K = assembler.banded_matrices(k)
    Q = assembler.load(k)
    peaks = [("mass matrix", _peak(M.head, M.coupling, M.band), ""),
             ("stiffness matrix", _peak(K.head, K.coupling, K.band), ""),
             ("load vector", _peak(Q), "")]
    if poses is not None:
        peaks += [("nominal acceleration", _peak(poses.acceleration), " m/s²"),
                  ("nominal angular acceleration",
                   _peak(poses.angular_acceleration, poses.angular_velocity**2), " rad/s²")]
    _refuse_beyond(settings, peaks, where)
    try:
        u = K.solve(Q)
    except SingularConfigurationError:
        return                       # the solver says so itself, with where
    _refuse_beyond(settings, [("static displacement", _peak(u), ""),
                              ("static strain energy", abs(0.5 * float(u @ Q)), " J")], where)


def _refuse_beyond(settings: dict, peaks, where: str) -> None:
    """Refuse the first of ``peaks`` ((what, peak, unit)) beyond :data:`RANGE` or not finite."""
    for what, peak, unit in peaks:
        if not peak <= RANGE:
            at = f" at {where}" if where else ""
            raise NumericalRangeError(
                f"{_blame(settings)} makes its {what}{at} {peak:.3g}{unit}; expected matrices, "
                f"loads and static state below {RANGE:.0e}, so that their squares stay finite")


def check_finite_results(settings: dict, time: np.ndarray, histories: dict) -> None:
    """Refuse results that hold inf or NaN (an overflow that :func:`check_range` did not
    foresee), naming the first such history and the first instant where it is not finite.

    ``histories`` maps a name to an array whose first axis is along ``time`` (s).
    """
    for name, a in histories.items():
        a = np.asarray(a)
        finite = np.isfinite(a.reshape(len(a), -1)).all(axis=1) if a.ndim else np.isfinite(a)
        if not np.all(finite):
            first = int(np.argmin(finite))
            raise NumericalRangeError(
                f"{_blame(settings)} makes its {name} non-finite from t = {time[first]:.4g} s "
                "(an overflow); expected results that stay finite")
