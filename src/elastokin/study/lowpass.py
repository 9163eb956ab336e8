"""Zero-phase Butterworth low-pass filtering in second-order sections.

The same filter as SciPy's ``butter(order, wn, output="sos")`` followed by ``sosfiltfilt(sos,
x, axis=0)`` (odd extension of ``3 (2 n_sections + 1)`` samples at either end, initial states
scaled to the first sample, forwards then backwards), in the same arithmetic order, so the two
agree to round-off. Why not SciPy's: importing ``scipy.signal`` takes 1.3–2.9 s (it imports
``scipy.stats``), which every job that reduces a case to its indicators paid once, for a few
milliseconds of filtering.

Design (Oppenheim & Schafer, *Discrete-Time Signal Processing*, 3rd ed., §7.1–7.2): the analog
Butterworth prototype's poles ``p_k = −exp(iπ m / 2N)``, m = −N+1, −N+3, …, N−1, scaled to the
pre-warped cut-off ``ω = 4 tan(π wn / 2)`` (sampling rate 2, so ``wn`` is the cut-off over the
Nyquist frequency), mapped by the bilinear transform ``z = (4 + s) / (4 − s)``; the N zeros go
to z = −1. Conjugate pole pairs make the sections, the pair nearest the unit circle last, and
the gain goes into the first section (SciPy's ``zpk2sos`` with ``pairing="nearest"``).
"""

from __future__ import annotations

import numpy as np

from ..jit import njit


def butter_lowpass_sos(order: int, wn: float) -> np.ndarray:
    """Second-order sections ``(n_sections, 6)`` of a digital Butterworth low-pass filter.

    Parameters
    ----------
    order : int
        Filter order N, even (each section holds one conjugate pole pair).
    wn : float
        Cut-off frequency over the Nyquist frequency, 0 < wn < 1.

    Returns
    -------
    ndarray (N / 2, 6)
        Rows ``[b0, b1, b2, 1, a1, a2]`` of ``H(z) = Π (b0 + b1 z⁻¹ + b2 z⁻²) /
        (1 + a1 z⁻¹ + a2 z⁻²)``.
    """
    if order < 2 or order % 2:
        raise ValueError(f"order: expected an even filter order of at least 2, got {order!r}")
    if not 0.0 < wn < 1.0:
        raise ValueError(f"wn: expected a cut-off between 0 and 1 (of the Nyquist frequency), "
                         f"got {wn!r}")
    m = np.arange(-order + 1, order, 2)
    warped = 2 * 2.0 * np.tan(np.pi * wn / 2.0)
    poles_s = -np.exp(1j * np.pi * m / (2 * order)) * warped
    gain_s = warped ** order
    poles_z = (4.0 + poles_s) / (4.0 - poles_s)
    gain_z = gain_s * np.real(1.0 / np.prod(4.0 - poles_s))
    # one pole of each conjugate pair, the pair nearest the unit circle in the last section
    upper = poles_z[np.imag(poles_z) > 0]
    upper = upper[np.argsort(-np.abs(1 - np.abs(upper)))]
    sos = np.zeros((order // 2, 6))
    sos[:, :3] = (1.0, 2.0, 1.0)                     # (1 + z⁻¹)², the double zero at z = −1
    sos[:, 3] = 1.0
    sos[:, 4] = -2.0 * np.real(upper)
    sos[:, 5] = np.real(upper * np.conj(upper))
    sos[0, :3] *= gain_z
    return sos


def _initial_states(sos: np.ndarray) -> np.ndarray:
    """The states ``(n_sections, 2)`` of a step response at rest at 1 (SciPy's
    ``sosfilt_zi``): each section's ``(I − Aᵀ) z = b[1:] − a[1:] b0`` for its companion matrix
    A, scaled by the DC gain of the sections before it."""
    zi = np.empty((sos.shape[0], 2))
    scale = 1.0
    for s, (b0, b1, b2, _, a1, a2) in enumerate(sos):
        i_minus_a = np.array([[1.0 + a1, -1.0], [a2, 1.0]])
        zi[s] = scale * np.linalg.solve(i_minus_a, np.array([b1 - a1 * b0, b2 - a2 * b0]))
        scale *= (b0 + b1 + b2) / (1.0 + a1 + a2)
    return zi


@njit(cache=True)
def _filter_sections(sos, x, zi):
    """Run the columns of ``x`` (n_samples, n_columns) through the sections in place, direct
    form II transposed, from the states ``zi`` (n_sections, 2, n_columns), also in place."""
    n_sections = sos.shape[0]
    for j in range(x.shape[1]):
        for n in range(x.shape[0]):
            x_cur = x[n, j]
            for s in range(n_sections):
                x_new = sos[s, 0] * x_cur + zi[s, 0, j]
                zi[s, 0, j] = sos[s, 1] * x_cur - sos[s, 4] * x_new + zi[s, 1, j]
                zi[s, 1, j] = sos[s, 2] * x_cur - sos[s, 5] * x_new
                x_cur = x_new
            x[n, j] = x_cur


def filtfilt(sos: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Zero-phase filtering of ``x`` along its first axis (samples) by the sections ``sos``:
    forwards then backwards over the signal extended at either end by its point reflection
    (odd extension) of ``3 (2 n_sections + 1)`` samples.

    ``sos`` (n_sections, 6) holds rows ``[b0, b1, b2, 1, a1, a2]`` of sections of second
    order (b2, a2 ≠ 0), as :func:`butter_lowpass_sos` makes them; SciPy shortens the
    extension for first-order sections, which this function does not take.

    Raises
    ------
    ValueError
        If ``x`` has no more samples than the extension.
    """
    x = np.asarray(x, dtype=float)
    edge = 3 * (2 * sos.shape[0] + 1)
    if x.shape[0] <= edge:
        raise ValueError(f"filtfilt: expected more than {edge} samples, got {x.shape[0]}")
    columns = x.reshape(x.shape[0], -1)
    ext = np.concatenate([2 * columns[0] - columns[edge:0:-1], columns,
                          2 * columns[-1] - columns[-2:-edge - 2:-1]])
    zi = _initial_states(sos)[:, :, None]
    states = zi * ext[0]
    _filter_sections(sos, ext, states)
    ext = np.ascontiguousarray(ext[::-1])
    states = zi * ext[0]
    _filter_sections(sos, ext, states)
    return ext[::-1][edge:-edge].reshape(x.shape)


def load_kernel() -> None:
    """Load the filter's compiled kernel, compiling it if numba's cache is cold (about 1 s):
    the workflow does this once before its jobs start, as it does for the solver's kernels."""
    filtfilt(butter_lowpass_sos(2, 0.5), np.zeros(16))
