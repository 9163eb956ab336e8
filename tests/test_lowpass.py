"""The zero-phase Butterworth low-pass filter of the dynamic-share indicator
(elastokin.study.lowpass) against SciPy's design and filtering (an independent program), and
against the closed-form Butterworth magnitude."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from elastokin.study.lowpass import butter_lowpass_sos, filtfilt

signal = pytest.importorskip("scipy.signal")


@pytest.mark.parametrize("order", [2, 4, 6, 8])
@pytest.mark.parametrize("wn", [1e-5, 1e-3, 0.01, 0.3, 0.9])
def test_sections_equal_scipys_design(order, wn):
    # truth: scipy.signal.butter(N, Wn, output="sos"), the same sections in the same order
    ours = butter_lowpass_sos(order, wn)
    scipys = signal.butter(order, wn, output="sos")
    np.testing.assert_allclose(ours, scipys, rtol=1e-13, atol=1e-13 * np.abs(scipys).max())


@pytest.mark.parametrize("order", [2, 4, 8])
@pytest.mark.parametrize("wn", [0.02, 0.2, 0.6])
def test_magnitude_is_butterworths(order, wn):
    # truth: |H(e^{iω})|² = 1 / (1 + (tan(ω/2) / tan(π wn/2))^(2N)) for the bilinear-transformed
    # Butterworth filter (Oppenheim & Schafer, eq. 7.37 with the pre-warped cut-off)
    sos = butter_lowpass_sos(order, wn)
    w = np.linspace(0.01, 0.99, 50) * np.pi
    z = np.exp(-1j * w)
    h = np.prod([(b0 + b1 * z + b2 * z**2) / (1 + a1 * z + a2 * z**2)
                 for b0, b1, b2, _, a1, a2 in sos], axis=0)
    expected = 1.0 / (1.0 + (np.tan(w / 2) / np.tan(np.pi * wn / 2)) ** (2 * order))
    np.testing.assert_allclose(np.abs(h) ** 2, expected, rtol=1e-9, atol=1e-14)


@settings(max_examples=30, deadline=None)
@given(wn=st.floats(1e-4, 0.95), n=st.integers(16, 400), columns=st.integers(1, 4),
       seed=st.integers(0, 2**32 - 1))
def test_filtfilt_equals_scipys_sosfiltfilt(wn, n, columns, seed):
    # truth: scipy.signal.sosfiltfilt(sos, x, axis=0) (odd padding of 3 (2 n_sections + 1)
    # samples, initial states from sosfilt_zi)
    x = np.random.default_rng(seed).normal(size=(n, columns)).cumsum(axis=0)
    sos = signal.butter(4, wn, output="sos")
    expected = signal.sosfiltfilt(sos, x, axis=0)
    np.testing.assert_allclose(filtfilt(sos, x), expected, rtol=0,
                               atol=1e-12 * max(1.0, np.abs(x).max()))


def test_filtfilt_keeps_shape_and_passes_a_constant():
    # unit DC gain, and initial states of a step response at rest at the first sample: a
    # constant passes exactly (to round-off), with no transient at either end
    sos = butter_lowpass_sos(4, 0.05)
    x = np.full((300, 2, 3), 3.0) * np.array([1.0, -2.0, 0.5])
    y = filtfilt(sos, x)
    assert y.shape == x.shape
    np.testing.assert_allclose(y, x, rtol=1e-12)


def test_a_tone_at_the_cut_off_is_halved():
    # forwards and backwards: |H|² = 1/2 at the cut-off, so a tone there comes out at half
    # its amplitude, and in phase (zero-phase)
    n, wn = 20000, 0.02
    k = np.arange(n)
    x = np.sin(np.pi * wn * k)
    y = filtfilt(butter_lowpass_sos(4, wn), x)
    middle = slice(n // 4, 3 * n // 4)
    np.testing.assert_allclose(y[middle], 0.5 * x[middle], atol=2e-3)


@pytest.mark.parametrize("order, wn, key", [(3, 0.1, "order"), (0, 0.1, "order"),
                                            (4, 0.0, "wn"), (4, 1.0, "wn"),
                                            (4, float("nan"), "wn")])
def test_bad_design_arguments_are_named(order, wn, key):
    with pytest.raises(ValueError, match=f"^{key}: expected"):
        butter_lowpass_sos(order, wn)


def test_too_short_a_signal_is_refused():
    with pytest.raises(ValueError, match="expected more than 15 samples, got 15"):
        filtfilt(butter_lowpass_sos(4, 0.1), np.zeros(15))
