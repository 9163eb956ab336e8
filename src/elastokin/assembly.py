"""Assembly of the KED system of a flexible parallel robot (paper (7)–(13)).

Each limb's flexible link runs from the cylinder exit C_m (clamped to the rigid oscillating rod:
displacement and angle zero, curvature free) to the spherical joint S_m (curvature zero: no moment,
no torque; angles free; displacement tied to the platform by paper (10),
u_S = Δp + Δθ × (S_m − p)). The system coordinates are

    h_q = [h_0, x_1, …, x_n],   h_0 = (Δp, Δθ) the platform's small displacement (fixed frame),

with x_m the free DOF of link m in its local frame, ordered field by field (torsion, bending v,
bending w, axial: :data:`FIELD_ORDER`; node by node within a field). The fields of a straight
link do not couple, so in this order a link's block is block diagonal by field and banded with a
half-bandwidth of 2 × (the field's DOF per node) − 1: 5 for ``hermite5``, 3 for ``hermite3``
(node by node it would be 17 and 11). The matrices have the block-arrow shape of
:mod:`elastokin.arrow`.

All elements of a link have the same length L_e = (L_m − l_o) / n_e, so the assembled link
matrices are a diagonal scaling of reference matrices assembled once (see
:func:`elastokin.elements.scale_factors`): per step only the scale vectors, the tip transfer
matrices T_m and the loads change, and everything is batched over the limbs.

The scale factors are monomials in the element length, t_i = c_i L_e^(d_i + 1/2) and
s_i = c'_i L_e^(d_i − p_f/2), so every block of a link's matrices is a short sum
Σ_p L_e^p B_p over a handful of powers p (5 for the stiffness and 5 for the mass of
``hermite5``). The blocks that the solver needs (the free DOF as a band, their coupling to the
tip, the tip block) are stacked once for all powers, and c_M M_q + c_K K_q at any instant is one
small matrix product, weights (n_l, P) @ stack (P, ·) (:meth:`SystemAssembler.combined`),
returned as a :class:`~elastokin.arrow.BandedArrow` for the banded solver.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from . import elements
from .arrow import ArrowMatrix, BandedArrow, half_bandwidth, lower_band
from .elements import BeamProperties
from .spatial import cross

_STRAINS = {"axial_strain": 1, "curvature_v": 2, "curvature_w": 2, "twist_rate": 1}

#: Link vectors up to this size are multiplied by the dense reference matrices in the products
#: batched over all instants, longer ones by their sparse form.
_DENSE_PRODUCT_LIMIT = 160


@dataclass(frozen=True, eq=False)
class LinkModel:
    """Reference matrices and DOF bookkeeping of one link of ``n_elements`` equal elements.

    The full link vector ζ is node-major (node 0 at the cylinder exit, node n_e at the spherical
    joint), with the element's node-DOF order. ``free`` are the indices that stay unknowns, in
    field-major order (:func:`field_major`), ``tip`` the three displacement DOF at the
    spherical joint (tied to the platform).
    """

    kind: str
    n_elements: int
    props: BeamProperties
    dofs_per_node: int
    M_hat: np.ndarray
    K_hat: np.ndarray
    free: np.ndarray
    tip: np.ndarray
    node_fraction: np.ndarray      # (n_nodes,) position of each node along the link, 0…1
    station_fraction: np.ndarray   # (n_stations,) stress stations along the link, 0…1
    recovery: dict                 # quantity -> (n_stations, N) reference recovery matrix

    @property
    def n_dof(self) -> int:
        """Size of the full link vector."""
        return self.M_hat.shape[0]

    def tiled(self, per_node: np.ndarray) -> np.ndarray:
        """A per-node-DOF array (..., dpn) repeated over the link's nodes: (..., N)."""
        return np.tile(per_node, self.n_elements + 1)

    @cached_property
    def tables(self) -> SolverTables:
        """The link's reference data for the solver kernels (built once per link model)."""
        return solver_tables(self)

    @cached_property
    def sparse(self) -> dict:
        """M̂ ("M"), K̂ ("K") and the strain recovery matrices (by quantity) as
        ``scipy.sparse`` arrays, for products batched over many instants."""
        import scipy.sparse

        out = {"M": scipy.sparse.csr_array(self.M_hat), "K": scipy.sparse.csr_array(self.K_hat)}
        out.update({q: scipy.sparse.csr_array(B) for q, B in self.recovery.items()})
        return out


#: The order of the fields in a link's free DOF: torsion, which does not couple to the platform
#: (the spherical joint carries no torque), first; then the bending fields, whose last element
#: couples; the axial field, whose last free DOF couples, last. The rows that couple to the
#: platform then all lie in the last ~half of the block, and the Schur complement's forward
#: substitution starts there.
FIELD_ORDER: tuple[str, ...] = ("torsion", "bending_v", "bending_w", "axial")


def field_major(kind: str, indices: np.ndarray) -> np.ndarray:
    """Link-vector ``indices`` reordered field by field (in the order of :data:`FIELD_ORDER`),
    keeping their order within a field."""
    lay = elements.layout(kind)
    rank = np.array([FIELD_ORDER.index(f) for f in lay.field])
    indices = np.asarray(indices)
    return indices[np.lexsort((indices, rank[indices % lay.dofs_per_node]))]


@lru_cache(maxsize=32)
def link_model(kind: str, n_elements: int, props: BeamProperties,
               stations_per_element: int = 2) -> LinkModel:
    """Assemble the reference matrices of a link and its constraint bookkeeping.

    Cached: the same arguments return the same (immutable, read-only arrays) model, so that
    its :attr:`LinkModel.tables` are built once per process.
    """
    lay = elements.layout(kind)
    dpn = lay.dofs_per_node
    n_nodes = n_elements + 1
    N = dpn * n_nodes
    Me, Ke = elements.reference_matrices(kind)
    M_hat, K_hat = np.zeros((N, N)), np.zeros((N, N))
    for e in range(n_elements):
        idx = slice(e * dpn, (e + 2) * dpn)
        M_hat[idx, idx] += Me
        K_hat[idx, idx] += Ke

    disp, angle, curv = lay.displacement_dofs, lay.angle_dofs, lay.curvature_dofs
    clamped = np.concatenate([disp, angle])                 # node 0
    tip = n_elements * dpn + disp
    tip_zero = n_elements * dpn + curv                      # no moment, no torque at S_m
    fixed = np.concatenate([clamped, tip, tip_zero])
    free = field_major(kind, np.setdiff1d(np.arange(N), fixed))

    xi = np.linspace(0.0, 1.0, stations_per_element + 1)
    rows = elements.strain_recovery(kind, xi)
    n_st = n_elements * stations_per_element + 1
    recovery = {}
    for quantity in _STRAINS:
        B = np.zeros((n_st, N))
        for e in range(n_elements):
            # the last element also contributes its far end (the spherical joint)
            k = stations_per_element + (1 if e == n_elements - 1 else 0)
            B[e * stations_per_element: e * stations_per_element + k,
              e * dpn:(e + 2) * dpn] = rows[quantity][:k]
        recovery[quantity] = _read_only(B)
    return LinkModel(
        kind=kind, n_elements=n_elements, props=props, dofs_per_node=dpn,
        M_hat=_read_only(M_hat), K_hat=_read_only(K_hat), free=_read_only(free),
        tip=_read_only(np.array(tip)), node_fraction=_read_only(np.linspace(0.0, 1.0, n_nodes)),
        station_fraction=_read_only(np.linspace(0.0, 1.0, n_st)), recovery=recovery,
    )


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def local_frames(direction: np.ndarray) -> np.ndarray:
    """Local frames of links along unit vectors ``direction`` (..., 3): (..., 3, 3), columns x y z.

    x = e; y = normalize(Z × e), or normalize(Y × e) when e is within 8° of Z; z = x × y. For the
    reference robot (limbs near X) y lies in the plane of limb 1's motion and z points up.
    """
    e = np.asarray(direction, float)
    helper = np.broadcast_to(np.array([0.0, 0.0, 1.0]), e.shape).copy()
    near_z = np.abs(e[..., 2]) > 0.99
    helper[near_z] = (0.0, 1.0, 0.0)
    y = cross(helper, e)
    y /= np.linalg.norm(y, axis=-1, keepdims=True)
    z = cross(e, y)
    return np.stack([e, y, z], axis=-1)


def skew(v: np.ndarray) -> np.ndarray:
    """[v]×, the cross-product matrix of v (..., 3): (..., 3, 3)."""
    S = np.zeros(v.shape + (3,))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    return S - np.swapaxes(S, -1, -2)


def tip_transfer(frames: np.ndarray, arms: np.ndarray) -> np.ndarray:
    """T_m (..., 3, 6): the local displacement of S_m from h_0 = (Δp, Δθ), paper (10).

    u_S = Δp + Δθ × r_m = [I, −[r_m]×] h_0 in the fixed frame, then rotated into the link frame.
    """
    G = np.concatenate([np.broadcast_to(np.eye(3), arms.shape + (3,)), -skew(arms)], axis=-1)
    return np.swapaxes(frames, -1, -2) @ G


@dataclass(frozen=True, eq=False)
class StructureHistory:
    """The instantaneous structure at every instant: the data that the system matrices need.

    Shapes: n_t instants, n_l limbs, N link DOF.
    """

    element_length: np.ndarray     # (n_t, n_l) m
    frames: np.ndarray             # (n_t, n_l, 3, 3)
    transfer: np.ndarray           # (n_t, n_l, 3, 6)
    link_load_field: np.ndarray    # (n_t, n_l, N) nodal (g − a_r), local frame, m/s^2 and 1/s^2
    platform_mass: np.ndarray      # (n_t, 6, 6) M_0 = diag(m I, R I_B Rᵀ)
    platform_load: np.ndarray      # (n_t, 6) weight minus nominal inertia wrench

    @property
    def n_instants(self) -> int:
        return self.element_length.shape[0]


def structure_history(link: LinkModel, mechanism, poses, kin) -> StructureHistory:
    """Precompute the instantaneous structure along a trajectory.

    Parameters
    ----------
    link : LinkModel
    mechanism : elastokin.mechanism.Mechanism
    poses : elastokin.trajectory.PoseHistory
    kin : elastokin.kinematics.LimbKinematics
    """
    l_o = mechanism.cylinder_length
    exposed = kin.length - l_o
    Le = exposed / link.n_elements
    frames = local_frames(kin.direction)
    transfer = tip_transfer(frames, kin.arm)

    # Nominal acceleration of the link's material points: linear in the distance s from A_m,
    # a(s) = L̈ e + 2 L̇ ė + s ë (DESIGN §2), so nodal values and one slope describe it exactly.
    s_nodes = l_o + exposed[..., None] * link.node_fraction          # (n_t, n_l, n_nodes)
    a_nodes = kin.point_acceleration(s_nodes)
    field = mechanism.gravity - a_nodes                                # (n_t, n_l, n_nodes, 3)
    RT = np.swapaxes(frames, -1, -2)[:, :, None]                       # (n_t, n_l, 1, 3, 3)
    field_local = (RT @ field[..., None])[..., 0]
    slope_local = (np.swapaxes(frames, -1, -2) @ (-kin.direction_acceleration)[..., None])[..., 0]

    lay = elements.layout(link.kind)
    dpn = lay.dofs_per_node
    load = np.zeros(field_local.shape[:3] + (dpn,))
    load[..., lay.displacement_dofs] = field_local
    # the field's slope d/dx onto the angle DOF: θ_z = v′, θ_y = −w′
    load[..., lay.index("theta_z")] = slope_local[..., None, 1]
    load[..., lay.index("theta_y")] = -slope_local[..., None, 2]
    link_load = load.reshape(load.shape[0], load.shape[1], -1)

    platform = mechanism.platform
    R = poses.rotation
    I_world = R @ platform.inertia @ np.swapaxes(R, -1, -2)
    n_t = R.shape[0]
    M0 = np.zeros((n_t, 6, 6))
    M0[:, :3, :3] = platform.mass * np.eye(3)
    M0[:, 3:, 3:] = I_world
    w, dw = poses.angular_velocity, poses.angular_acceleration
    Iw = (I_world @ w[..., None])[..., 0]
    Q0 = np.concatenate([
        platform.mass * (mechanism.gravity - poses.acceleration),
        -((I_world @ dw[..., None])[..., 0] + cross(w, Iw)),
    ], axis=-1)
    return StructureHistory(Le, frames, transfer, link_load, M0, Q0)


def length_monomials(link: LinkModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(c_t, e_t, c_s, e_s), each (N,): the link's scale vectors of
    :func:`elastokin.elements.scale_factors` as monomials in the element length,
    t_i = c_t,i L_e^e_t,i and s_i = c_s,i L_e^e_s,i.

    From t_i = √(m_f L) L^d(i) and s_i = √(k_f) L^(d(i) − p_f/2), p_f = 2 q_f − 1 with q_f the
    derivative order of the field's strain.
    """
    lay = elements.layout(link.kind)
    dpn = lay.dofs_per_node
    strain_order = {field: q for field, q in elements.STRAIN_MEASURES.values()}
    d = np.asarray(lay.derivative_order, float)
    p = np.array([2 * strain_order[f] - 1 for f in lay.field], float)
    c_t, c_s = elements.scale_factors(link.kind, link.props, 1.0)
    return (link.tiled(c_t[:dpn]), link.tiled(d + 0.5), link.tiled(c_s[:dpn]),
            link.tiled(d - p / 2))


def _power_stack(A_hat, c, e, free, tip, w) -> tuple[np.ndarray, np.ndarray]:
    """(powers (P,), stack (P, n_cols)): the blocks of diag(c L^e) Â diag(c L^e) as
    Σ_p L^p B_p, each row B_p flattened as [free-free lower band (n_f, w + 1), free-tip
    (n_f, 3), tip-tip (3, 3)]."""
    exponent = e[:, None] + e[None, :]
    scaled = c[:, None] * A_hat * c[None, :]
    powers = np.unique(exponent[A_hat != 0])

    def flat(A):
        return np.concatenate([lower_band(A[np.ix_(free, free)], w).ravel(),
                               A[np.ix_(free, tip)].ravel(), A[np.ix_(tip, tip)].ravel()])

    values, exponents = flat(scaled), flat(exponent)
    return powers, np.where(exponents == powers[:, None], values, 0.0)


@dataclass(frozen=True, eq=False)
class SolverTables:
    """What the solver needs of a link, independent of the instant (see :func:`solver_tables`).

    Dense blocks (free-free, free-tip, tip-tip) of M̂ and K̂ for
    :meth:`SystemAssembler.matrices`; the power stack for :meth:`SystemAssembler.combined`:
    ``stack`` (P, n_f (w + 1) + 3 n_f + 9), rows of the stiffness powers first, then of the
    mass powers (``is_mass``), ``powers`` (P,) their exponents of L_e, ``w`` the half-bandwidth
    of a link's free block; for :func:`elastokin.kernels.link_products`: the field-major
    ``order`` of the link vector, M̂ and K̂ in that order in band storage, the positions of the
    free and tip DOF in it.
    """

    M_blocks: tuple
    K_blocks: tuple
    w: int
    powers: np.ndarray
    is_mass: np.ndarray
    stack: np.ndarray
    order: np.ndarray
    M_band: np.ndarray
    K_band: np.ndarray
    free_position: np.ndarray
    tip_position: np.ndarray


def solver_tables(link: LinkModel) -> SolverTables:
    """Build the :class:`SolverTables` of a link (prefer the cached :attr:`LinkModel.tables`)."""
    f, c = link.free, link.tip
    M_blocks = (link.M_hat[np.ix_(f, f)], link.M_hat[np.ix_(f, c)], link.M_hat[np.ix_(c, c)])
    K_blocks = (link.K_hat[np.ix_(f, f)], link.K_hat[np.ix_(f, c)], link.K_hat[np.ix_(c, c)])

    # c_M M_q + c_K K_q as one product: weights (n_l, P) @ stack (P, n_cols), the weights
    # being c_K L_e^p over the stiffness powers and c_M L_e^p over the mass powers
    c_t, e_t, c_s, e_s = length_monomials(link)
    w = max(half_bandwidth(M_blocks[0]), half_bandwidth(K_blocks[0]))
    p_K, stack_K = _power_stack(link.K_hat, c_s, e_s, f, c, w)
    p_M, stack_M = _power_stack(link.M_hat, c_t, e_t, f, c, w)

    # the products kernel holds a link vector in field-major order (narrow bands)
    order = field_major(link.kind, np.arange(link.n_dof)).astype(np.int64)
    position = np.argsort(order)
    M_o, K_o = link.M_hat[np.ix_(order, order)], link.K_hat[np.ix_(order, order)]
    w_o = max(half_bandwidth(M_o), half_bandwidth(K_o))
    return SolverTables(
        M_blocks=M_blocks, K_blocks=K_blocks, w=w, powers=np.concatenate([p_K, p_M]),
        is_mass=np.concatenate([np.zeros(p_K.size), np.ones(p_M.size)]),
        stack=np.concatenate([stack_K, stack_M]), order=order,
        M_band=lower_band(M_o, w_o), K_band=lower_band(K_o, w_o),
        free_position=position[f].astype(np.int64), tip_position=position[c].astype(np.int64))


class SystemAssembler:
    """Builds M_q, K_q (as :class:`ArrowMatrix` or :class:`BandedArrow`) and Q_q at any instant
    of a structure history."""

    def __init__(self, link: LinkModel, structure: StructureHistory):
        self.link = link
        self.structure = structure
        self._tables = link.tables
        self._M, self._K = self._tables.M_blocks, self._tables.K_blocks
        # the scale vectors of every instant at once (they depend on the element length only)
        t, s = elements.scale_factors(link.kind, link.props, structure.element_length)
        dpn = link.dofs_per_node
        self._t, self._s = link.tiled(t[..., :dpn]), link.tiled(s[..., :dpn])
        # and the powers of the element length that weight the stacked reference blocks
        self._length_powers = structure.element_length[..., None] ** self._tables.powers
        # contiguous arrays for the kernels
        self._transfer = np.ascontiguousarray(structure.transfer, dtype=float)
        self._platform_mass = np.ascontiguousarray(structure.platform_mass, dtype=float)

    @property
    def n_dof(self) -> int:
        n_l = self.structure.element_length.shape[1]
        return 6 + n_l * self.link.free.size

    def scales(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Full-link mass and stiffness scale vectors (n_l, N) at instant k."""
        return self._t[k], self._s[k]

    def _arrow(self, blocks, scale, T, head) -> ArrowMatrix:
        ff, fc, cc = blocks
        f, c = self.link.free, self.link.tip
        sf, sc = scale[:, f], scale[:, c]
        body = sf[:, :, None] * ff * sf[:, None, :]
        coupling = (sf[:, :, None] * fc * sc[:, None, :]) @ T
        tipblock = sc[:, :, None] * cc * sc[:, None, :]
        head = head + np.einsum("kai,kab,kbj->ij", T, tipblock, T)
        return ArrowMatrix(head, coupling, body)

    def matrices(self, k: int) -> tuple[ArrowMatrix, ArrowMatrix]:
        """(M_q, K_q) at instant k."""
        t, s = self.scales(k)
        T = self.structure.transfer[k]
        M = self._arrow(self._M, t, T, self.structure.platform_mass[k])
        K = self._arrow(self._K, s, T, np.zeros((6, 6)))
        return M, K

    def combined(self, k: int, c_mass: float, c_stiffness: float) -> BandedArrow:
        """c_mass M_q + c_stiffness K_q at instant k, with banded bodies, from one product of
        the length powers with the stacked reference blocks (see the module notes)."""
        from . import kernels

        tables = self._tables
        weights = self._length_powers[k] * (c_stiffness + (c_mass - c_stiffness) * tables.is_mass)
        head, coupling, band = kernels.tip_blocks_to_arrow(
            weights @ tables.stack, self.link.free.size, tables.w, self._transfer[k],
            c_mass * self._platform_mass[k])
        return BandedArrow(head, coupling, band)

    def banded_matrices(self, k: int) -> tuple[BandedArrow, BandedArrow]:
        """(M_q, K_q) at instant k with banded bodies (for the banded solver and the sparse
        modal analysis); the same matrices as :meth:`matrices`."""
        return self.combined(k, 1.0, 0.0), self.combined(k, 0.0, 1.0)

    def _through(self, which: str, X: np.ndarray) -> np.ndarray:
        """The link's matrix ``which`` (M̂ "M", K̂ "K" or a strain recovery matrix by quantity)
        applied over the last axis of X (..., N): (..., rows). Dense BLAS for short links
        (faster up to N ≈ 200, measured), its sparse form (:attr:`LinkModel.sparse`, linear in
        N) for longer ones."""
        link = self.link
        if link.n_dof <= _DENSE_PRODUCT_LIMIT:
            A = {"M": link.M_hat, "K": link.K_hat}.get(which)
            return X @ (link.recovery[which] if A is None else A).T
        A = link.sparse[which]
        flat = X.reshape(-1, X.shape[-1])
        return (A @ flat.T).T.reshape(*X.shape[:-1], A.shape[0])

    def loads(self) -> np.ndarray:
        """Q_q at every instant, (n_t, n_dof), batched (see :meth:`load`)."""
        g = self.structure.link_load_field
        F = self._t * self._through("M", self._t * g)
        T = self.structure.transfer
        Q0 = self.structure.platform_load + np.einsum("tkai,tka->ti", T, F[:, :, self.link.tip])
        return np.concatenate([Q0, F[:, :, self.link.free].reshape(len(F), -1)], axis=1)

    def step(self, k: int, damping=None, load: np.ndarray | None = None) -> KedStep:
        """The system at instant k for :func:`elastokin.newmark.integrate`, with Rayleigh
        ``damping`` (or None) folded in and the matrices never formed beyond the blocks."""
        return KedStep(self, k, damping, self.load(k) if load is None else load)

    def link_matrices(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Full-link (M, K), each (n_l, N, N), local frames, at instant k (before constraints)."""
        t, s = self.scales(k)
        return (t[:, :, None] * self.link.M_hat * t[:, None, :],
                s[:, :, None] * self.link.K_hat * s[:, None, :])

    def link_loads(self, k: int, mass_scale: np.ndarray | None = None) -> np.ndarray:
        """Full-link consistent loads (n_l, N) at instant k: gravity and the rigid-body inertia
        load of paper (6), F_3 = −M_e δ̈_r, in the local frames."""
        t = self.scales(k)[0] if mass_scale is None else mass_scale
        return t * self._through("M", t * self.structure.link_load_field[k])

    def load(self, k: int, mass_scale: np.ndarray | None = None) -> np.ndarray:
        """Q_q at instant k: the links' consistent loads (:meth:`link_loads`), the loads at the
        spherical joints carried to the platform, and the platform's weight and nominal
        inertia wrench."""
        F = self.link_loads(k, mass_scale)
        T = self.structure.transfer[k]
        Q0 = self.structure.platform_load[k] + np.einsum("kai,ka->i", T, F[:, self.link.tip])
        return np.concatenate([Q0, F[:, self.link.free].ravel()])

    def product(self, which: str, q: np.ndarray, k: np.ndarray) -> np.ndarray:
        """M_q or K_q (``which`` = "M" or "K") at instants k applied to system vectors q:
        rows (len(k), n_dof), batched over the instants without forming the matrices.

        The system matrices are the link matrices transferred to the system coordinates,
        A = Gᵀ A_link G with ζ = G q (:meth:`link_dofs`), plus the platform's own mass
        (:func:`elastokin.kernels.link_product_along`).
        """
        from . import kernels

        if which not in ("M", "K"):
            raise ValueError(f"product: expected which = 'M' or 'K', got {which!r}")
        k = np.asarray(k)
        every = k.shape == (len(self._t),) and bool((k == np.arange(len(k))).all())
        pick = (lambda a: a) if every else (lambda a: a[k])   # a whole history: no copies
        tables = self._tables
        mass = which == "M"
        return kernels.link_product_along(
            pick(self._t if mass else self._s), tables.order,
            tables.M_band if mass else tables.K_band, tables.free_position,
            tables.tip_position, pick(self._transfer),
            pick(self._platform_mass) if mass else np.zeros((0, 6, 6)),
            np.ascontiguousarray(q, dtype=float))

    def link_dofs(self, q: np.ndarray, k: np.ndarray) -> np.ndarray:
        """Full link vectors ζ (len(k), n_l, N) from system vectors q (len(k), n_dof) at instants k."""
        n_l = self.structure.element_length.shape[1]
        zeta = np.zeros((len(k), n_l, self.link.n_dof))
        zeta[:, :, self.link.free] = q[:, 6:].reshape(len(k), n_l, -1)
        zeta[:, :, self.link.tip] = (self.structure.transfer[k] @ q[:, None, :6, None])[..., 0]
        return zeta

    def link_end_forces(self, q: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Forces (n_l, 3), fixed frame, that the structure applies on each link at its
        cylinder exit (the clamp reaction) and at its spherical joint (the platform), from the
        link's own stiffness, deformation and load: K_m ζ_m − F_m at those DOF (statics)."""
        _, K = self.link_matrices(k)
        zeta = self.link_dofs(np.asarray(q)[None], np.array([k]))[0]
        residual = np.einsum("kij,kj->ki", K, zeta) - self.link_loads(k)
        frames = self.structure.frames[k]
        disp = elements.layout(self.link.kind).displacement_dofs
        clamp = np.einsum("kab,kb->ka", frames, residual[:, disp])
        tip = np.einsum("kab,kb->ka", frames, residual[:, self.link.tip])
        return clamp, tip

    def strains(self, q: np.ndarray, k: np.ndarray) -> dict[str, np.ndarray]:
        """u′, v″, w″, φ′ at the stress stations: arrays (len(k), n_l, n_stations), SI units."""
        zeta = self.link_dofs(q, k)
        lay = elements.layout(self.link.kind)
        d = self.link.tiled(np.asarray(lay.derivative_order, float))
        Le = self.structure.element_length[k][..., None]
        out = {}
        for quantity, order in _STRAINS.items():
            scaled = zeta * Le ** (d - order)
            out[quantity] = self._through(quantity, scaled)
        return out


class KedStep:
    """The KED system at one instant in the :class:`~elastokin.newmark.StepSystem` protocol.

    ``effective`` builds c_M M + c_C C + c_K K as one :class:`BandedArrow` from the stacked
    reference blocks (:meth:`SystemAssembler.combined`), which the banded kernels factor and
    solve; ``apply`` multiplies through the links (ζ = G q, y = Gᵀ A ζ) without forming a
    matrix, in one kernel call (:func:`elastokin.kernels.link_products`).
    """

    def __init__(self, assembler: SystemAssembler, k: int, damping, load: np.ndarray):
        self.asm, self.k, self.load = assembler, k, load
        self.a, self.b = (0.0, 0.0) if damping is None else (damping.a, damping.b)

    def effective(self, c_mass: float, c_damping: float, c_stiffness: float) -> BandedArrow:
        return self.asm.combined(self.k, c_mass + c_damping * self.a,
                                 c_stiffness + c_damping * self.b)

    def apply(self, x_mass, x_damping, x_stiffness) -> np.ndarray:
        from . import kernels

        zero = np.zeros(self.load.size)
        xm = zero if x_mass is None else np.ascontiguousarray(x_mass, dtype=float)
        xd = zero if x_damping is None else np.ascontiguousarray(x_damping, dtype=float)
        xk = zero if x_stiffness is None else np.ascontiguousarray(x_stiffness, dtype=float)
        asm, k = self.asm, self.k
        tables = asm._tables
        return kernels.link_products(asm._t[k], asm._s[k], tables.order, tables.M_band,
                                     tables.K_band, tables.free_position, tables.tip_position,
                                     asm._transfer[k], asm._platform_mass[k], xm, xd, xk,
                                     self.a, self.b)
