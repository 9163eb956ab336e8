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
:mod:`elastokin.fe.arrow`.

All elements of a link have the same length L_e = (L_m − l_o) / n_e, so the assembled link
matrices are a diagonal scaling of reference matrices assembled once (see
:func:`elastokin.fe.elements.scale_factors`): per step only the scale vectors, the tip transfer
matrices T_m and the loads change, and everything is batched over the limbs.

The scale factors are monomials in the element length, t_i = c_i L_e^(d_i + 1/2) and
s_i = c'_i L_e^(d_i − p_f/2), so every block of a link's matrices is a short sum
Σ_p L_e^p B_p over a handful of powers p (5 for the stiffness and 5 for the mass of
``hermite5``). The blocks that the solver needs (the free DOF as a band, their coupling to the
tip, the tip block) are stacked once for all powers, and c_M M_q + c_K K_q at any instant is one
small matrix product, weights (n_l, P) @ stack (P, ·)
(:meth:`elastokin.fe.system.SystemAssembler.combined`), returned as a
:class:`~elastokin.fe.arrow.BandedArrow` for the banded solver.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from ..model.joints import RIGID_JOINTS, JointStiffness
from ..model.spatial import cross
from . import elements, geometric
from .arrow import half_bandwidth, lower_band
from .elements import BeamProperties
from .joints import joint_matrix
from .recovery import strain_recovery
from .shear_link import ShearTables, ShearTerms, shear_tables, shear_terms
from .stacks import element_power_stack as _element_power_stack
from .stacks import power_stack as _power_stack
from .stacks import station_matrix as _station_matrix

STRAIN_ORDERS = {"axial_strain": 1, "curvature_v": 2, "curvature_w": 2, "twist_rate": 1}
"""The strains recovered along a link and the derivative of the field each one is."""


@dataclass(frozen=True, eq=False)
class LinkModel:
    """Reference matrices and DOF bookkeeping of one link of ``n_elements`` equal elements.

    The full link vector ζ is node-major (node 0 at the cylinder exit, node n_e at the spherical
    joint), with the element's node-DOF order, then the joint node of a compliant spherical
    joint (:mod:`elastokin.fe.joints`: three displacement entries, none with a rigid joint).
    ``free`` are the indices that stay unknowns, in field-major order (:func:`field_major`),
    ``tip`` the three displacement DOF tied to the platform: the tip node's with a rigid
    spherical joint, the joint node's with a compliant one; ``spherical`` the tip node's
    displacement DOF either way. ``joint`` is the springs' constant stiffness (N, N) of
    compliant joints, None with rigid joints.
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
    shear: ShearTerms | None = None  # shear-deformable bending (M̂, K̂ then axial + torsion)
    spherical: np.ndarray | None = None  # (3,) the tip node's displacement DOF
    joint: np.ndarray | None = None      # (N, N) the joint springs, N/m and N·m/rad

    @property
    def n_dof(self) -> int:
        """Size of the full link vector."""
        return self.M_hat.shape[0]

    @property
    def n_node_dofs(self) -> int:
        """Entries of the link vector that belong to the link's nodes (the rest: joint node)."""
        return self.dofs_per_node * (self.n_elements + 1)

    def tiled(self, per_node: np.ndarray) -> np.ndarray:
        """A per-node-DOF array (..., dpn) repeated over the link's nodes, then 0 for the
        entries of the joint node: (..., N)."""
        per_node = np.asarray(per_node)
        out = np.zeros((*per_node.shape[:-1], self.n_dof), dtype=per_node.dtype)
        nodes = out[..., :self.n_node_dofs].reshape(
            *per_node.shape[:-1], self.n_elements + 1, per_node.shape[-1])
        # one broadcast assignment: reshaping a broadcast view copies element by element
        nodes[...] = per_node[..., None, :]
        return out

    @cached_property
    def tables(self) -> SolverTables:
        """The link's reference data for the solver kernels (built once per link model)."""
        return solver_tables(self)

    @cached_property
    def geometric(self) -> GeometricTables:
        """The link's geometric-stiffness data for the solver (built once per link model)."""
        return geometric_tables(self)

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


#: The fields of the joint node's three entries (local u, v, w).
JOINT_NODE_FIELDS: tuple[str, ...] = ("axial", "bending_v", "bending_w")


def field_major(kind: str, indices: np.ndarray, n_node_dofs: int | None = None) -> np.ndarray:
    """Link-vector ``indices`` reordered field by field (in the order of :data:`FIELD_ORDER`),
    keeping their order within a field; indices from ``n_node_dofs`` on are the joint node's
    (:data:`JOINT_NODE_FIELDS`), last in their fields, next to the tip node they spring to."""
    lay = elements.layout(kind)
    rank = np.array([FIELD_ORDER.index(f) for f in lay.field])
    indices = np.asarray(indices)
    of_index = rank[indices % lay.dofs_per_node]
    if n_node_dofs is not None:
        joint_rank = np.array([FIELD_ORDER.index(f) for f in JOINT_NODE_FIELDS])
        in_joint = indices >= n_node_dofs
        of_index = np.where(in_joint, joint_rank[np.clip(indices - n_node_dofs, 0, 2)],
                            of_index)
    return indices[np.lexsort((indices, of_index))]


@lru_cache(maxsize=32)
def link_model(kind: str, n_elements: int, props: BeamProperties,
               stations_per_element: int = 2, shear_coefficient: float | None = None,
               joints: JointStiffness = RIGID_JOINTS) -> LinkModel:
    """Assemble the reference matrices of a link and its constraint bookkeeping.

    With ``shear_coefficient`` κ (``hermite3`` only) the link's bending is shear-deformable
    (:mod:`elastokin.fe.timoshenko`): M̂, K̂ hold the axial and torsion fields and
    :attr:`LinkModel.shear` the weighted bending terms. With compliant ``joints``
    (:mod:`elastokin.fe.joints`) the DOF of a compliant joint are free and
    :attr:`LinkModel.joint` holds its springs.

    Cached: the same arguments return the same (immutable, read-only arrays) model, so that
    its :attr:`LinkModel.tables` are built once per process.
    """
    lay = elements.layout(kind)
    dpn = lay.dofs_per_node
    n_nodes = n_elements + 1
    n_nodes_dof = dpn * n_nodes
    N = n_nodes_dof + joints.n_joint_dofs
    Me, Ke = elements.reference_matrices(kind)
    if shear_coefficient is not None:
        if kind != "hermite3":
            raise ValueError(f"shear-deformable links need the hermite3 element, got {kind!r}")
        from .timoshenko import base_matrices

        Me, Ke = base_matrices()
    M_hat, K_hat = np.zeros((N, N)), np.zeros((N, N))
    for e in range(n_elements):
        idx = slice(e * dpn, (e + 2) * dpn)
        M_hat[idx, idx] += Me
        K_hat[idx, idx] += Ke

    disp, angle, curv = lay.displacement_dofs, lay.angle_dofs, lay.curvature_dofs
    spherical = n_elements * dpn + disp
    joint_node = np.arange(n_nodes_dof, N)
    tip = spherical if joints.spherical_translation is None else joint_node
    tip_zero = n_elements * dpn + curv                      # no moment, no torque at S_m
    fixed = [tip, tip_zero]
    if joints.clamp_translation is None:
        fixed.append(disp)                                  # node 0
    if joints.clamp_rotation is None:
        fixed.append(angle)
    free = field_major(kind, np.setdiff1d(np.arange(N), np.concatenate(fixed)), n_nodes_dof)
    joint = None if joints.rigid else _read_only(
        joint_matrix(joints, N, disp, angle, spherical, joint_node))

    xi = np.linspace(0.0, 1.0, stations_per_element + 1)
    rows = strain_recovery(kind, xi)
    n_st = n_elements * stations_per_element + 1
    recovery = {quantity: _read_only(_padded(_station_matrix(rows[quantity], n_elements,
                                                             stations_per_element, dpn), N))
                for quantity in STRAIN_ORDERS}
    shear = None if shear_coefficient is None else shear_terms(
        shear_coefficient, n_elements, xi, stations_per_element, N)
    return LinkModel(
        kind=kind, n_elements=n_elements, props=props, dofs_per_node=dpn,
        M_hat=_read_only(M_hat), K_hat=_read_only(K_hat), free=_read_only(free),
        tip=_read_only(np.array(tip)), node_fraction=_read_only(np.linspace(0.0, 1.0, n_nodes)),
        station_fraction=_read_only(np.linspace(0.0, 1.0, n_st)), recovery=recovery,
        shear=shear, spherical=_read_only(np.array(spherical)), joint=joint,
    )


def _padded(B: np.ndarray, N: int) -> np.ndarray:
    """Values on the link's node DOF (..., n) and zeros for the joint node: (..., N); B itself
    without a joint node."""
    extra = N - B.shape[-1]
    return np.pad(B, [(0, 0)] * (B.ndim - 1) + [(0, extra)]) if extra else B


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


def tip_transfer(frames: np.ndarray, arms: np.ndarray) -> np.ndarray:
    """T_m (..., 3, 6): the local displacement of S_m from h_0 = (Δp, Δθ), paper (10).

    u_S = Δp + Δθ × r_m = [I, −[r_m]×] h_0 in the fixed frame, then rotated into the link frame:
    T_m = [Fᵀ, −Fᵀ[r_m]×], whose row a is (f_a, r_m × f_a) for the frame's axis f_a, since
    f_a · (Δθ × r_m) = (r_m × f_a) · Δθ.
    """
    from .structure_kernels import tip_transfer_matrices

    frames, arms = (np.asarray(a, dtype=float) for a in (frames, arms))
    shape = np.broadcast_shapes(frames.shape[:-2], arms.shape[:-1])
    frames = np.ascontiguousarray(np.broadcast_to(frames, (*shape, 3, 3)))
    arms = np.ascontiguousarray(np.broadcast_to(arms, (*shape, 3)))
    out = np.empty((*shape, 3, 6))
    tip_transfer_matrices(frames.reshape(-1, 3, 3), arms.reshape(-1, 3), out.reshape(-1, 3, 6))
    return out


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
    mechanism : elastokin.model.mechanism.Mechanism
    poses : elastokin.model.trajectory.PoseHistory
    kin : elastokin.model.kinematics.LimbKinematics
    """
    from .structure_kernels import link_load_field

    l_o = mechanism.cylinder_length
    exposed = kin.length - l_o
    Le = exposed / link.n_elements
    frames = local_frames(kin.direction)
    transfer = tip_transfer(frames, kin.arm)

    # Nominal acceleration of the link's material points: linear in the distance s from A_m,
    # a(s) = L̈ e + 2 L̇ ė + s ë (docs/model.md §2, kin.point_acceleration), so nodal values
    # and one slope describe it exactly. In the link frame g − a(s) = c − s d, with
    # c = Fᵀ(g − L̈ e − 2 L̇ ė) and d = Fᵀ ë per limb and instant: no vector per node is
    # formed in the fixed frame.
    s_nodes = l_o + exposed[..., None] * link.node_fraction          # (n_t, n_l, n_nodes)
    c = np.einsum("tlba,tlb->tla", frames, mechanism.gravity - kin.sliding_acceleration)
    d = np.einsum("tlba,tlb->tla", frames, kin.direction_acceleration)

    lay = elements.layout(link.kind)
    # c − s d on the displacement DOF of each node, the field's slope d/dx, −d, on the angle
    # DOF θ_z = v′, θ_y = −w′, zero elsewhere and on the joint node
    link_load = np.zeros((*s_nodes.shape[:2], link.n_dof))
    link_load_field(c, d, s_nodes, lay.dofs_per_node,
                    np.asarray(lay.displacement_dofs, dtype=np.int64), lay.index("theta_z"),
                    lay.index("theta_y"), link_load)

    platform = mechanism.platform
    R = poses.rotation
    I_world = R @ platform.inertia @ np.swapaxes(R, -1, -2)
    M0 = np.zeros((R.shape[0], 6, 6))
    M0[:, :3, :3] = platform.mass * np.eye(3)
    M0[:, 3:, 3:] = I_world
    w, dw = poses.angular_velocity, poses.angular_acceleration
    Iw = np.einsum("tab,tb->ta", I_world, w)
    Q0 = np.concatenate([
        platform.mass * (mechanism.gravity - poses.acceleration),
        -(np.einsum("tab,tb->ta", I_world, dw) + cross(w, Iw)),
    ], axis=-1)
    return StructureHistory(Le, frames, transfer, link_load, M0, Q0)


def length_monomials(link: LinkModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(c_t, e_t, c_s, e_s), each (N,): the link's scale vectors of
    :func:`elastokin.fe.elements.scale_factors` as monomials in the element length,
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


def node_scales(link: LinkModel, element_length: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The scale vectors t, s of :func:`elastokin.fe.elements.scale_factors` on one node's
    DOF, (..., dpn) each, at element lengths (...), m: from :func:`length_monomials`, with
    each distinct power of L_e evaluated once."""
    dpn = link.dofs_per_node
    c_t, e_t, c_s, e_s = (a[:dpn] for a in length_monomials(link))
    exponents, of_dof = np.unique(np.concatenate([e_t, e_s]), return_inverse=True)
    return (_monomials(element_length, c_t, exponents, of_dof[:dpn]),
            _monomials(element_length, c_s, exponents, of_dof[dpn:]))


def length_powers(element_length: np.ndarray, powers: np.ndarray) -> np.ndarray:
    """L_e^p (..., P) at element lengths (...), m, for the exponents ``powers`` (P,)."""
    return _monomials(element_length, np.ones(len(powers)), powers, np.arange(len(powers)))


def _monomials(element_length, coefficient, exponents, of_column) -> np.ndarray:
    """coefficient[i] L_e^exponents[of_column[i]] (..., len(of_column)) at element lengths
    (...), each distinct power once (:func:`elastokin.fe.structure_kernels.monomials`)."""
    from .structure_kernels import monomials

    Le = np.asarray(element_length, dtype=float)
    out = np.empty((*Le.shape, len(of_column)))
    monomials(np.ascontiguousarray(Le).ravel(), np.asarray(coefficient, dtype=float),
              np.asarray(exponents, dtype=float), np.asarray(of_column, dtype=np.int64),
              out.reshape(-1, len(of_column)))
    return out


@dataclass(frozen=True, eq=False)
class SolverTables:
    """What the solver needs of a link, independent of the instant (see :func:`solver_tables`).

    Dense blocks (free-free, free-tip, tip-tip) of M̂ and K̂ for
    :meth:`SystemAssembler.matrices`; the power stack for :meth:`SystemAssembler.combined`:
    ``stack`` (P, n_f (w + 1) + 3 n_f + 9), rows of the stiffness powers first, then of the
    mass powers (``is_mass``), ``powers`` (P,) their exponents of L_e, ``w`` the half-bandwidth
    of a link's free block; for :func:`elastokin.fe.link_kernels.link_products`: the field-major
    ``order`` of the link vector, M̂ and K̂ in that order in band storage, the positions of the
    free and tip DOF in it; ``joint_band`` (J, N, w_o + 1) the springs of compliant joints in
    that order (J = 1; J = 0 with rigid joints), their product with scale 1 (they do not
    depend on the element length), and their blocks a last stiffness row of ``stack``
    (power 0).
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
    joint_band: np.ndarray
    shear: ShearTables | None = None


def solver_tables(link: LinkModel) -> SolverTables:
    """Build the :class:`SolverTables` of a link (prefer the cached :attr:`LinkModel.tables`)."""
    f, c = link.free, link.tip
    M_blocks = (link.M_hat[np.ix_(f, f)], link.M_hat[np.ix_(f, c)], link.M_hat[np.ix_(c, c)])
    K_blocks = (link.K_hat[np.ix_(f, f)], link.K_hat[np.ix_(f, c)], link.K_hat[np.ix_(c, c)])

    # c_M M_q + c_K K_q as one product: weights (n_l, P) @ stack (P, n_cols), the weights
    # being c_K L_e^p over the stiffness powers and c_M L_e^p over the mass powers
    c_t, e_t, c_s, e_s = length_monomials(link)
    w = max(half_bandwidth(M_blocks[0]), half_bandwidth(K_blocks[0]))
    terms = () if link.shear is None else (*link.shear.M_terms, *link.shear.K_terms)
    joints = () if link.joint is None else (link.joint,)
    for A in (*terms, *joints):
        w = max(w, half_bandwidth(A[np.ix_(f, f)]))
    p_K, stack_K = _power_stack(link.K_hat, c_s, e_s, f, c, w)
    p_M, stack_M = _power_stack(link.M_hat, c_t, e_t, f, c, w)
    for A in joints:
        # a constant term: scale 1, power 0 of the element length
        p_J, stack_J = _power_stack(A, np.ones(link.n_dof), np.zeros(link.n_dof), f, c, w)
        p_K, stack_K = np.concatenate([p_K, p_J]), np.concatenate([stack_K, stack_J])

    # the products kernel holds a link vector in field-major order (narrow bands)
    order = field_major(link.kind, np.arange(link.n_dof), link.n_node_dofs).astype(np.int64)
    position = np.argsort(order)
    M_o, K_o = link.M_hat[np.ix_(order, order)], link.K_hat[np.ix_(order, order)]
    w_o = max(half_bandwidth(M_o), half_bandwidth(K_o),
              *(half_bandwidth(A[np.ix_(order, order)]) for A in (*terms, *joints)))
    joint_band = np.array([lower_band(A[np.ix_(order, order)], w_o) for A in joints])
    return SolverTables(
        M_blocks=M_blocks, K_blocks=K_blocks, w=w, powers=np.concatenate([p_K, p_M]),
        is_mass=np.concatenate([np.zeros(p_K.size), np.ones(p_M.size)]),
        stack=np.concatenate([stack_K, stack_M]), order=order,
        M_band=lower_band(M_o, w_o), K_band=lower_band(K_o, w_o),
        free_position=position[f].astype(np.int64), tip_position=position[c].astype(np.int64),
        joint_band=joint_band.reshape(len(joints), link.n_dof, w_o + 1),
        shear=None if link.shear is None else shear_tables(
            link.shear, length_monomials(link), f, c, w, order, w_o))


@dataclass(frozen=True, eq=False)
class GeometricTables:
    """The geometric stiffness of a link whose elements carry axial forces P_e (one per element):
    K_G = Σ_e P_e Σ_p L_e^p G_{e,p} (:mod:`elastokin.fe.geometric`).

    For :meth:`elastokin.fe.system.SystemAssembler.combined`: ``stack`` (n_e P_G, n_cols), row
    e P_G + p the blocks of G_{e,p} flattened like :attr:`SolverTables.stack` (same band
    ``w``), ``powers`` (P_G,) the exponents; the weight of a row at an instant is P_e L_e^p.
    For the products of the energy balance: the reference element matrix ``Gr``, the
    exponents ``exponent`` of its scale g_i = L^exponent_i, and ``element_position``
    (n_e, 2n), the position of each element DOF in the kernel order of
    :attr:`SolverTables.order`.
    """

    powers: np.ndarray
    stack: np.ndarray
    Gr: np.ndarray
    exponent: np.ndarray
    element_position: np.ndarray


def geometric_tables(link: LinkModel) -> GeometricTables:
    """Build the :class:`GeometricTables` of a link (prefer the cached
    :attr:`LinkModel.geometric`)."""
    tables = link.tables
    Gr = geometric.reference_geometric_matrix(link.kind)
    exponent = geometric.geometric_exponents(link.kind)
    dpn, n_el = link.dofs_per_node, 2 * link.dofs_per_node
    powers, stack = _element_power_stack(Gr, exponent, link.n_elements, dpn, link.n_dof,
                                         link.free, link.tip, tables.w)
    position = np.argsort(tables.order)
    element_position = np.array([position[e * dpn + np.arange(n_el)]
                                 for e in range(link.n_elements)], dtype=np.int64)
    return GeometricTables(powers=_read_only(powers), stack=_read_only(stack),
                           Gr=Gr, exponent=exponent,
                           element_position=_read_only(element_position))
