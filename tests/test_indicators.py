"""The vibrating share of a sweep's errors (elastokin.study.indicators.dynamic_share) against
signals whose quasi-static and vibrating parts are known in closed form.

A displacement error e(t) = A sin(ω_s t) + B sin(ω_v t), with ω_s far below the cut-off (a
quarter of the first natural frequency) and ω_v far above it, has the quasi-static velocity
A ω_s cos(ω_s t) and the vibrating velocity B ω_v cos(ω_v t); its share is
mean |vibrating part| / mean |velocity| away from the ends of the path.
"""

import numpy as np
import pytest
import xarray as xr

from elastokin.study.indicators import dynamic_share


def errors_dataset(f1, dt, duration, f_slow, f_vibration, A=1e-5, B=2e-7):
    t = dt * np.arange(round(duration / dt) + 1)
    ws, wv = 2 * np.pi * f_slow, 2 * np.pi * f_vibration
    along = np.array([1.0, 0.5, -0.25])                    # the same signal on three axes
    e = (A * np.sin(ws * t) + B * np.sin(wv * t))[:, None] * along
    v = (A * ws * np.cos(ws * t) + B * wv * np.cos(wv * t))[:, None] * along
    a = (-A * ws**2 * np.sin(ws * t) - B * wv**2 * np.sin(wv * t))[:, None] * along
    dims = ("case", "time", "axis")
    ds = xr.Dataset(
        {"displacement_error": (dims, e[None]), "velocity_error": (dims, v[None]),
         "acceleration_error": (dims, a[None]),
         "rotation_error": (dims, 0 * e[None]), "angular_velocity_error": (dims, 0 * v[None]),
         "angular_acceleration_error": (dims, 0 * a[None]),
         "natural_frequency": (("case", "modal_time", "mode"), np.full((1, 2, 2), f1))},
        coords={"time": t, "mode": [1, 2], "case": ["one"]})
    keep = slice(int(0.05 * t.size), t.size - int(0.05 * t.size))
    share_v = (np.abs(B * wv * np.cos(wv * t))[keep].mean()
               / np.abs(A * ws * np.cos(ws * t) + B * wv * np.cos(wv * t))[keep].mean())
    share_a = (np.abs(B * wv**2 * np.sin(wv * t))[keep].mean()
               / np.abs(A * ws**2 * np.sin(ws * t) + B * wv**2 * np.sin(wv * t))[keep].mean())
    return ds, share_v, share_a


def test_the_share_is_the_vibrating_part_of_the_velocity_and_acceleration():
    # cut-off 10 Hz: the 1 Hz motion passes, the 80 Hz vibration is attenuated by (1/8)^8
    ds, share_v, share_a = errors_dataset(f1=40.0, dt=2e-4, duration=2.0, f_slow=1.0,
                                          f_vibration=80.0)
    velocity, acceleration = dynamic_share(ds)
    assert float(velocity.sel(case="one")) == pytest.approx(share_v, rel=0.02)
    assert float(acceleration.sel(case="one")) == pytest.approx(share_a, rel=0.02)
    assert 0.5 < share_v < 1 and share_a > 0.95      # the signal tests both ends of the share


def test_a_slender_link_s_low_cut_off_is_filtered_without_failing():
    """f1 = 0.3977 Hz at dt = 0.2 ms (the paper's literal 2 mm copper links on a copper
    platform): Wn = 4e-5, where the 4th-order Butterworth filter in transfer-function form has
    an exactly singular initial state. The quasi-static part passes through, the vibration
    does not."""
    ds, share_v, _ = errors_dataset(f1=0.39767868088363644, dt=2e-4, duration=60.0,
                                    f_slow=0.005, f_vibration=5.0)
    velocity, acceleration = (float(x.sel(case="one")) for x in dynamic_share(ds))
    assert np.isfinite(velocity) and np.isfinite(acceleration)
    assert velocity == pytest.approx(share_v, rel=0.05)
