"""The 3-vector helpers against numpy's own implementations (the truth here)."""

import numpy as np
import pytest

from elastokin.model.spatial import cross


@pytest.mark.parametrize("shape_a, shape_b", [((3,), (3,)), ((7, 3), (3,)), ((4, 5, 3), (5, 3)),
                                              ((1, 5, 3), (4, 1, 3))])
def test_cross_equals_numpy_with_broadcasting(shape_a, shape_b):
    rng = np.random.default_rng(len(shape_a) + len(shape_b))
    a, b = rng.normal(size=shape_a), rng.normal(size=shape_b)
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), rtol=1e-15, atol=1e-15)


def test_cross_of_the_basis_is_right_handed():
    e = np.eye(3)
    np.testing.assert_array_equal(cross(e[0], e[1]), e[2])
    np.testing.assert_array_equal(cross(e[1], e[2]), e[0])
    np.testing.assert_array_equal(cross(e[2], e[0]), e[1])
