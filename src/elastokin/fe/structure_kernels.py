"""Compiled kernels of the structure along a path: the powers of the links' element lengths,
the tip transfer matrices and the links' load field, each in one pass over the instants.

numpy's broadcasting made each of these several passes over arrays of every instant, and
``x ** e`` with an array of exponents calls the general ``pow`` per entry. The exponents of a
link's scale vectors are half-integers and those of its stacked reference blocks integers, so
a power is here a product of the length or its reciprocal and at most one square root (within
a few ulp of ``pow``). On the reference case's 6 s path (30,001 instants) the structure and
the assembler took 0.16–0.24 s to build before, and 0.07 s with these kernels (in one process,
the kernels loaded).

Each kernel fills an array its caller allocates: numpy asks the operating system for
transparent huge pages on large arrays (``madvise``), numba's allocator does not, and on a
virtual machine the first touch of ordinary pages costs more than computing their contents
(the load field of that path: 23 ms allocated by numba, 7 ms by numpy).

Compiled by numba like :mod:`elastokin.fe.kernels`, and imported only where called.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit

__all__ = ["link_load_field", "monomials", "tip_transfer_matrices"]


@njit(cache=True)
def _integer_power(x, k):
    """x^k for an integer k ≥ 0 by repeated squaring."""
    result = 1.0
    base = x
    while k > 0:
        if k & 1:
            result *= base
        base *= base
        k >>= 1
    return result


@njit(cache=True)
def monomials(x, coefficient, exponent, of_column, out):
    """out (n, m) = coefficient[i] · x[k]^exponent[of_column[i]] for the lengths x (n,) > 0,
    m, each distinct power (``exponent`` (E,)) of an entry evaluated once: by products of x
    or 1/x and a square root where the exponent is a multiple of ½, by ``pow`` otherwise."""
    n, m, E = x.size, of_column.size, exponent.size
    whole = np.zeros(E, dtype=np.int64)          # k of x^k or x^k √x
    half = np.zeros(E, dtype=np.bool_)
    general = np.zeros(E, dtype=np.bool_)
    for e in range(E):
        twice = 2.0 * exponent[e]
        general[e] = twice != np.floor(twice) or abs(twice) > 64.0
        if not general[e]:
            whole[e] = int(np.floor(exponent[e]))
            half[e] = twice != 2.0 * whole[e]
    p = np.empty(E)
    for j in range(n):
        xj = x[j]
        root = np.sqrt(xj)
        for e in range(E):
            if general[e]:
                p[e] = xj ** exponent[e]
                continue
            k = whole[e]
            v = _integer_power(xj, k) if k >= 0 else 1.0 / _integer_power(xj, -k)
            p[e] = v * root if half[e] else v
        for i in range(m):
            out[j, i] = coefficient[i] * p[of_column[i]]


@njit(cache=True)
def tip_transfer_matrices(frames, arms, out):
    """out (n, 3, 6) = T with row a (f_a, r × f_a) for the frame axes f_a, the columns of
    ``frames`` (n, 3, 3), and the arms r (n, 3) (:func:`elastokin.fe.assembly.tip_transfer`)."""
    for k in range(frames.shape[0]):
        r0, r1, r2 = arms[k, 0], arms[k, 1], arms[k, 2]
        for a in range(3):
            f0, f1, f2 = frames[k, 0, a], frames[k, 1, a], frames[k, 2, a]
            out[k, a, 0] = f0
            out[k, a, 1] = f1
            out[k, a, 2] = f2
            out[k, a, 3] = r1 * f2 - r2 * f1
            out[k, a, 4] = r2 * f0 - r0 * f2
            out[k, a, 5] = r0 * f1 - r1 * f0


@njit(cache=True)
def link_load_field(c, d, s_nodes, dofs_per_node, displacement_dofs, theta_z, theta_y, out):
    """The links' nodal load field into ``out`` (n_t, n_l, n_dof), zero on entry: on node j of
    a link at distance s_j from its base, c − s_j d on the displacement DOF
    (``displacement_dofs`` (3,), the local axes), the slope −d_y on θ_z and d_z on θ_y; every
    other DOF and the joint node's (the DOF past the ``s_nodes.shape[2]`` nodes) stay zero.
    c, d (n_t, n_l, 3), s_nodes (n_t, n_l, n_nodes)."""
    n_t, n_l, n_nodes = s_nodes.shape
    for k in range(n_t):
        for m in range(n_l):
            row = out[k, m]
            for j in range(n_nodes):
                base = j * dofs_per_node
                s = s_nodes[k, m, j]
                for axis in range(3):
                    row[base + displacement_dofs[axis]] = c[k, m, axis] - s * d[k, m, axis]
                row[base + theta_z] = -d[k, m, 1]
                row[base + theta_y] = d[k, m, 2]
