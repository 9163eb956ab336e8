"""Small spatial-vector helpers on arrays of 3-vectors (last axis), shared by the kinematics,
the trajectories and the assembly.

``numpy.cross`` normalises and moves axes on every call, which costs tens of microseconds;
the kinematics of a single pose makes a dozen of them, more than its own arithmetic.
"""

from __future__ import annotations

import numpy as np


def cross(a, b) -> np.ndarray:
    """a × b over the last axis (length 3) of two broadcastable arrays; as ``numpy.cross``.

    >>> cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    array([0., 0., 1.])
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out
