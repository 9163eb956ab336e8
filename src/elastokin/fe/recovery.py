"""Interpolation and strain recovery on a beam element of :mod:`elastokin.fe.elements`.

The displacement, twist and their derivatives at points ``xi = x / L`` of an element, and the
strain-displacement rows of the four strain measures (axial strain u', curvatures v'' and w'',
twist rate φ'), as reference rows times a length scaling of the nodal DOF: the physical value is
``R @ (recovery_scale(kind, quantity, L) * q)`` for every element of a link at once.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .elements import (
    FIELD_COMPONENT,
    FIELDS,
    STRAIN_MEASURES,
    ElementKind,
    as_points,
    field_rows,
    layout,
)

__all__ = ["recovery_scale", "shape_functions", "station_deflection", "station_rows",
           "strain_recovery"]


def shape_functions(kind: ElementKind, xi, derivative: int = 0) -> dict[str, np.ndarray]:
    """Reference interpolation rows of the displacement and twist.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}
    xi : float or array_like, shape (m,)
        Points on the element, ``xi = x / L`` in [0, 1].
    derivative : int, optional
        Order ``k`` of the derivative with respect to ``xi`` (default 0).

    Returns
    -------
    dict of str to ndarray, shape (m, 2n)
        Keys ``"u"``, ``"v"``, ``"w"`` (m) and ``"phi"`` (rad). The physical value of the
        ``k``-th derivative along ``x`` is ``sum_i R[:, i] * L**(d(i) - k) * q_i`` (see
        :func:`recovery_scale`).
    """
    rows = field_rows(kind, as_points(xi), derivative)
    return {FIELD_COMPONENT[f]: rows[f] for f in FIELDS}


def strain_recovery(kind: ElementKind, xi) -> dict[str, np.ndarray]:
    """Reference strain-displacement rows of the four strain measures.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}
    xi : float or array_like, shape (m,)
        Points on the element, ``xi = x / L`` in [0, 1].

    Returns
    -------
    dict of str to ndarray, shape (m, 2n)
        ``"axial_strain"`` ``u'`` (order 1, dimensionless), ``"curvature_v"`` ``v''`` and
        ``"curvature_w"`` ``w''`` (order 2, 1/m; the true second derivatives, the sign of
        ``theta_y`` and ``kappa_y`` accounted for) and ``"twist_rate"`` ``phi'`` (order 1,
        rad/m). The physical value is ``B @ (recovery_scale(kind, quantity, L) * q)``.

    Notes
    -----
    With these, the axial stress at the point ``(y, z)`` of the section is
    ``E (u' - y v'' - z w'')`` and the bending moments are ``Mz = E Iz v''``,
    ``My = -E Iy w''``, the torque ``Mx = G J phi'``.
    """
    xi = as_points(xi)
    out = {}
    for name, (field, order) in STRAIN_MEASURES.items():
        out[name] = field_rows(kind, xi, order)[field]
    return out


def recovery_scale(kind: ElementKind, quantity: str | int, L: float | np.ndarray) -> np.ndarray:
    """Length scaling of the rows of :func:`strain_recovery` or :func:`shape_functions`.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}
    quantity : str or int
        A key of :data:`STRAIN_MEASURES`, or the derivative order ``k`` along ``x`` (``0`` for
        the values of :func:`shape_functions`).
    L : float or ndarray, shape (...)
        Element length(s), m.

    Returns
    -------
    ndarray, shape (..., 2n)
        ``L**(d(i) - k)``: the physical quantity is ``R @ (scale * q)``.
    """
    k = STRAIN_MEASURES[quantity][1] if isinstance(quantity, str) else int(quantity)
    d = layout(kind).element_derivative_order
    L = np.asarray(L, dtype=float)
    return L[..., None] ** (d - k)


def station_rows(assembler) -> np.ndarray:
    """Reference interpolation matrices (3, n_stations, N) of a link's local displacement
    (u, v, w) at its stations from the full link vector ζ with the length scaling applied
    (ζ_i L_e^d(i)), stations as in :class:`~elastokin.fe.assembly.LinkModel`; ``assembler``
    is a :class:`~elastokin.fe.system.SystemAssembler` (its link)."""
    link = assembler.link
    kind, per = link.kind, len(link.station_fraction) // link.n_elements
    rows = shape_functions(kind, np.linspace(0.0, 1.0, per + 1))
    dpn = link.dofs_per_node
    out = np.zeros((3, link.station_fraction.size, link.n_dof))
    for c, name in enumerate("uvw"):
        for e in range(link.n_elements):
            # the last element also gives its far end, the spherical joint
            n = per + (1 if e == link.n_elements - 1 else 0)
            out[c, e * per:e * per + n, e * dpn:(e + 2) * dpn] = rows[name][:n]
    return out


def station_deflection(assembler, q: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Displacement of the links' centre lines at their stations, fixed frame:
    (len(k), n_l, n_stations, 3), in the units of the system vectors q (len(k), n_dof) at
    instants k."""
    k = np.asarray(k)
    zeta = assembler.link_dofs(q, k)
    d = np.asarray(layout(assembler.link.kind).derivative_order, float)
    scaled = zeta * assembler.structure.element_length[k][..., None] ** assembler.link.tiled(d)
    local = np.einsum("csn,kln->klsc", station_rows(assembler), scaled)
    return np.einsum("klab,klsb->klsa", assembler.structure.frames[k], local)


def rows_applied(X: np.ndarray, rows: np.ndarray, sparse, dense_limit: int) -> np.ndarray:
    """The matrix ``rows`` (R, N) applied over the last axis of X (..., N): (..., R). Dense
    BLAS up to ``dense_limit`` columns (faster up to N ≈ 200, measured), above it the sparse
    form that ``sparse()`` returns (linear in N; cached by the caller)."""
    if rows.shape[1] <= dense_limit:
        return X @ rows.T
    A = sparse()
    flat = X.reshape(-1, X.shape[-1])
    return (A @ flat.T).T.reshape(*X.shape[:-1], A.shape[0])


@lru_cache(maxsize=64)
def _power_blocks(link, quantity: str, order: int) -> tuple[np.ndarray, np.ndarray]:
    """The recovery rows of ``quantity`` split by the power of L_e they need: (powers (P,),
    blocks (P n_s, N)), block p the rows on the DOF whose d_i − order is powers[p]."""
    R = (link.shear.recovery[quantity.split(" ", 1)[1]] if quantity.startswith("shear ")
         else link.recovery[quantity])
    exponent = link.tiled(np.asarray(layout(link.kind).derivative_order)) - order
    powers = np.unique(exponent[np.any(R != 0, axis=0)])
    blocks = np.concatenate([np.where(exponent == p, R, 0.0) for p in powers])
    return powers.astype(float), blocks


@lru_cache(maxsize=64)
def _stacked_blocks(link, requests: tuple[tuple[str, int], ...]
                    ) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
    """The :func:`_power_blocks` of every (quantity, order) of ``requests`` stacked: (the
    powers of each, all blocks (Σ P n_s, N)), so that the link vectors meet them in one
    product."""
    parts = [_power_blocks(link, quantity, order) for quantity, order in requests]
    return tuple(powers for powers, _ in parts), np.concatenate([b for _, b in parts])


def recovered(link, requests, zeta: np.ndarray, Le: np.ndarray) -> dict[str, np.ndarray]:
    """Σ_i R_si ζ_i L_e^(d_i − order) at the stations (..., n_s) of link vectors zeta (..., N)
    with element lengths Le (...,), m, for each (quantity, order) of ``requests``, R the
    recovery matrix of ``quantity`` of ``link`` (a :class:`~elastokin.fe.assembly.LinkModel`):
    a strain, or "shear " + a curvature, the shear part of a Timoshenko curvature. Returns
    {quantity: (..., n_s)}.

    The derivative orders d_i take two or three values, so the rows are split by the power of
    L_e they need (:func:`_power_blocks`), and the rows of every quantity are applied in one
    compiled pass over the link vectors that skips the zeros of R
    (:func:`~elastokin.fe.link_kernels.rows_by_powers`, linear in N): no power or scaling of
    the (long) link vectors themselves.
    """
    from .link_kernels import rows_by_powers

    requests = tuple((quantity, int(order)) for quantity, order in requests)
    indptr, indices, data, row_power, row_out, powers = _compressed_rows(link, requests)
    n_s = link.station_fraction.size
    flat = np.ascontiguousarray(zeta, dtype=float).reshape(-1, zeta.shape[-1])
    out = np.zeros((flat.shape[0], len(requests) * n_s))
    rows_by_powers(flat, np.ascontiguousarray(Le, dtype=float).reshape(-1), indptr, indices,
                   data, row_power, row_out, powers, out)
    out = out.reshape(*zeta.shape[:-1], len(requests), n_s)
    return {quantity: out[..., q, :] for q, (quantity, _) in enumerate(requests)}


@lru_cache(maxsize=64)
def _compressed_rows(link, requests: tuple[tuple[str, int], ...]):
    """The rows of :func:`_stacked_blocks` for :func:`~elastokin.fe.link_kernels.rows_by_powers`:
    their CSR arrays, each row's power (an index into the powers of all requests, end to end)
    and its output column (request q, station s: q n_s + s)."""
    import scipy.sparse

    all_powers, blocks = _stacked_blocks(link, requests)
    n_s = link.station_fraction.size
    row_power, row_out, first = [], [], 0
    for q, powers in enumerate(all_powers):
        for p in range(powers.size):
            row_power += [first + p] * n_s
            row_out += [q * n_s + s for s in range(n_s)]
        first += powers.size
    csr = scipy.sparse.csr_array(blocks)
    csr.sort_indices()
    return (csr.indptr.astype(np.int64), csr.indices.astype(np.int64), csr.data.astype(float),
            np.array(row_power, dtype=np.int64), np.array(row_out, dtype=np.int64),
            np.concatenate(all_powers).astype(float))
