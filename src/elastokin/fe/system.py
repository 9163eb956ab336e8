"""The KED system of a pose history: M_q, K_q and Q_q at any instant, and the per-step
operator of the Newmark integration (paper (11)–(13)).

:class:`SystemAssembler` evaluates the link matrices from the power stack of
:class:`~elastokin.fe.assembly.SolverTables` (one small product per instant), ties them to the
platform through the tip transfer matrices of the :class:`~elastokin.fe.assembly.StructureHistory`
and returns them as block-arrow matrices; :class:`~elastokin.fe.ked_step.KedStep` is what
:func:`elastokin.solve.newmark.integrate` asks of the system at each step.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import elements, geometric
from .arrow import ArrowMatrix, BandedArrow
from .assembly import STRAIN_ORDERS, LinkModel, StructureHistory, length_powers, node_scales
from .ked_step import KedStep
from .recovery import recovered, rows_applied

#: Instants a batched pass over a path takes at a time (loads, strains, the march of a case):
#: the temporaries of a block stay small, and fresh memory is slow to touch.
BLOCK_INSTANTS = 2048

#: Link vectors up to this size are multiplied by the dense reference matrices in the products
#: batched over all instants, longer ones by their sparse form.
_DENSE_PRODUCT_LIMIT = 160


@dataclass(frozen=True, eq=False)
class KernelArrays:
    """What the compiled kernels read of a :class:`SystemAssembler`: the length powers
    (n_t, n_l, P) and ``is_mass`` (P,) that weight the power ``stack``, the free-block size
    ``n_f`` and half-bandwidth ``w``, the tip ``transfer`` (n_t, n_l, 3, 6), the
    ``platform_mass`` (n_t, 6, 6), the scale vectors ``t``, ``s`` per node (n_t, n_l, dpn) with
    ``scale_column`` (N,), the column of each link DOF's scale (−1: the joint node, scale 0),
    and the link's kernel ``order``, ``M_band``, ``K_band``, ``free`` and ``tip`` positions. With geometric
    stiffness: ``is_geometric`` (P,) marks the power columns of K_G (they are not in the
    Rayleigh damping), ``axial_force`` (n_t, n_l, n_e) the element forces (shape (0, 0, 0)
    without), ``element_length`` (n_t, n_l) and the element data of
    :class:`~elastokin.fe.assembly.GeometricTables` (``Gr``, ``geometric_exponent``,
    ``element_position``)."""

    length_powers: np.ndarray
    is_mass: np.ndarray
    is_geometric: np.ndarray
    stack: np.ndarray
    n_f: int
    w: int
    transfer: np.ndarray
    platform_mass: np.ndarray
    t: np.ndarray
    s: np.ndarray
    scale_column: np.ndarray
    order: np.ndarray
    M_band: np.ndarray
    K_band: np.ndarray
    free: np.ndarray
    tip: np.ndarray
    axial_force: np.ndarray
    element_length: np.ndarray
    Gr: np.ndarray
    geometric_exponent: np.ndarray
    element_position: np.ndarray
    shear_M_band: np.ndarray
    shear_K_band: np.ndarray
    shear_root_mass: np.ndarray
    shear_root_stiffness: np.ndarray
    shear_plane: np.ndarray
    joint_band: np.ndarray


class SystemAssembler:
    """Builds M_q, K_q (as :class:`ArrowMatrix` or :class:`BandedArrow`) and Q_q at any instant
    of a structure history.

    With ``axial_force`` (n_t, n_l, n_e), N, tension positive, the stiffness K_q includes the
    geometric stiffness K_G of the elements under those forces (:mod:`elastokin.fe.geometric`):
    its terms P_e L_e^p are further columns of the length powers that weight the stacked
    blocks (:attr:`~elastokin.fe.assembly.LinkModel.geometric`). The Rayleigh damping stays
    C_q = a M_q + b K_q of the elastic stiffness (:class:`~elastokin.fe.ked_step.KedStep`).

    With a shear-deformable link (:attr:`~elastokin.fe.assembly.LinkModel.shear`) the bending
    terms' weights a_j(L_e) L_e^p are further columns of the length powers, and each product
    adds the terms Σ_j diag(t_j) M̂_j diag(t_j) with t_j = t √a_j (:meth:`term_scales`).

    With compliant joints (:attr:`~elastokin.fe.assembly.LinkModel.joint`) K_q includes the
    springs, a constant term of each link's stiffness (:mod:`elastokin.fe.joints`), and so
    does the Rayleigh damping's K_q.
    """

    def __init__(self, link: LinkModel, structure: StructureHistory,
                 axial_force: np.ndarray | None = None):
        self.link = link
        self.structure = structure
        self._tables = link.tables
        self._M, self._K = self._tables.M_blocks, self._tables.K_blocks
        # the scale vectors of every instant at once (they depend on the element length only)
        # per node, not per link DOF: the nodes repeat them, and a long path's full scale
        # vectors would be the largest arrays of a case (link.tiled spreads them out)
        self._t_node, self._s_node = node_scales(link, structure.element_length)
        # and the powers of the element length that weight the stacked reference blocks
        self._length_powers = length_powers(structure.element_length, self._tables.powers)
        self._stack, self._is_mass = self._tables.stack, self._tables.is_mass
        self._is_geometric = np.zeros(self._tables.powers.size)
        self.axial_force = None
        self._shear_roots = None
        if link.shear is not None:
            self._add_shear()
        if axial_force is not None:
            self._add_geometric(np.asarray(axial_force, dtype=float))
        # contiguous arrays for the kernels
        self._transfer = np.ascontiguousarray(structure.transfer, dtype=float)
        self._platform_mass = np.ascontiguousarray(structure.platform_mass, dtype=float)

    def _add_geometric(self, axial_force: np.ndarray) -> None:
        Le = self.structure.element_length
        expected = Le.shape + (self.link.n_elements,)
        if axial_force.shape != expected:
            raise ValueError(f"axial_force: expected shape {expected}, got {axial_force.shape}")
        geo = self.link.geometric
        self.axial_force = axial_force
        terms = axial_force[..., None] * length_powers(Le, geo.powers)[..., None, :]
        self._length_powers = np.concatenate(
            [self._length_powers, terms.reshape(*Le.shape, -1)], axis=-1)
        self._stack = np.concatenate([self._stack, geo.stack])
        n_g = geo.stack.shape[0]
        self._is_mass = np.concatenate([self._is_mass, np.zeros(n_g)])
        self._is_geometric = np.concatenate([self._is_geometric, np.ones(n_g)])

    def _add_shear(self) -> None:
        from .timoshenko import term_weights

        link, Le = self.link, self.structure.element_length
        weights = term_weights(link.props, link.shear.kappa, Le)
        shape = Le.shape + (link.shear.n_terms, 3)
        mass, stiffness = np.zeros(shape), np.zeros(shape)
        for plane, field in ((1, "bending_v"), (2, "bending_w")):
            mass[..., plane] = np.moveaxis(weights[field][0], 0, -1)
            stiffness[..., plane] = np.moveaxis(weights[field][1], 0, -1)
        self._shear_roots = (np.sqrt(mass), np.sqrt(stiffness))
        sht = self._tables.shear
        of_row = np.where(sht.is_mass > 0, mass[..., sht.term, sht.plane],
                          stiffness[..., sht.term, sht.plane])
        self._length_powers = np.concatenate(
            [self._length_powers, length_powers(Le, sht.power) * of_row], axis=-1)
        self._stack = np.concatenate([self._stack, sht.stack])
        self._is_mass = np.concatenate([self._is_mass, sht.is_mass])
        self._is_geometric = np.concatenate([self._is_geometric, np.zeros(sht.power.size)])

    def term_scales(self, j: int, k) -> tuple[np.ndarray, np.ndarray]:
        """(t_j, s_j) (..., n_l, N) of the shear term j at instant(s) k: the scale vectors
        times the root of the term's weight in each DOF's bending plane (0 off bending)."""
        plane = self.link.shear.plane
        root_m, root_s = self._shear_roots
        t, s = self.link.tiled(self._t_node[k]), self.link.tiled(self._s_node[k])
        return (t * root_m[k][..., j, :][..., plane], s * root_s[k][..., j, :][..., plane])

    @property
    def n_terms(self) -> int:
        """Number of weighted shear terms (0 for an Euler-Bernoulli link)."""
        return 0 if self.link.shear is None else self.link.shear.n_terms

    @property
    def n_dof(self) -> int:
        n_l = self.structure.element_length.shape[1]
        return 6 + n_l * self.link.free.size

    @cached_property
    def kernel_arrays(self) -> KernelArrays:
        """The arrays that the compiled whole-trajectory kernels read
        (:mod:`elastokin.solve.compiled`), contiguous, gathered once per assembler."""
        tables = self._tables
        geo = self.link.geometric
        c = np.ascontiguousarray
        axial = np.zeros((0, 0, 0)) if self.axial_force is None else self.axial_force
        if self._shear_roots is None:
            N = self.link.n_dof
            sh_M = sh_K = np.zeros((0, N, tables.M_band.shape[1]))
            root_m = root_s = np.zeros((0, 0, 0, 3))
            plane = np.zeros(N, dtype=np.int64)
        else:
            sh_M, sh_K = tables.shear.M_band, tables.shear.K_band
            root_m, root_s = self._shear_roots
            plane = self.link.shear.plane
        return KernelArrays(
            length_powers=c(self._length_powers, dtype=float),
            is_mass=c(self._is_mass, dtype=float), is_geometric=c(self._is_geometric, float),
            stack=c(self._stack, dtype=float),
            n_f=int(self.link.free.size), w=int(tables.w), transfer=self._transfer,
            platform_mass=self._platform_mass, t=self._t_node, s=self._s_node,
            scale_column=self.link.tiled(np.arange(1, self.link.dofs_per_node + 1)) - 1,
            order=tables.order, M_band=tables.M_band,
            K_band=tables.K_band, free=tables.free_position, tip=tables.tip_position,
            axial_force=c(axial, dtype=float),
            element_length=c(self.structure.element_length, dtype=float),
            Gr=c(geo.Gr, dtype=float), geometric_exponent=c(geo.exponent, dtype=float),
            element_position=geo.element_position,
            shear_M_band=c(sh_M, dtype=float), shear_K_band=c(sh_K, dtype=float),
            shear_root_mass=c(root_m, dtype=float), shear_root_stiffness=c(root_s, dtype=float),
            # a writable copy: a read-only array is another type to numba, another compilation
            shear_plane=np.array(plane, dtype=np.int64), joint_band=c(tables.joint_band, float))

    def scales(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Full-link mass and stiffness scale vectors (n_l, N) at instant k."""
        return self.link.tiled(self._t_node[k]), self.link.tiled(self._s_node[k])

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
        f, c = self.link.free, self.link.tip
        if self.link.joint is not None:
            J = self.link.joint
            ones = np.ones_like(s)
            K = K + self._arrow((J[np.ix_(f, f)], J[np.ix_(f, c)], J[np.ix_(c, c)]), ones, T,
                                np.zeros((6, 6)))
        for j in range(self.n_terms):
            tj, sj = self.term_scales(j, k)
            Mj, Kj = self.link.shear.M_terms[j], self.link.shear.K_terms[j]
            blocks = [(A[np.ix_(f, f)], A[np.ix_(f, c)], A[np.ix_(c, c)]) for A in (Mj, Kj)]
            M = M + self._arrow(blocks[0], tj, T, np.zeros((6, 6)))
            K = K + self._arrow(blocks[1], sj, T, np.zeros((6, 6)))
        return M, K

    def combined(self, k: int, c_mass: float, c_stiffness: float,
                 c_geometric: float | None = None) -> BandedArrow:
        """c_mass M_q + c_stiffness K_e + c_geometric K_G at instant k (K_q = K_e + K_G; by
        default c_geometric = c_stiffness), with banded bodies, from one product of the length
        powers with the stacked reference blocks (see the module notes)."""
        from . import link_kernels

        tables = self._tables
        of_powers = c_stiffness + (c_mass - c_stiffness) * self._is_mass
        if self.axial_force is not None and c_geometric is not None:
            of_powers = np.where(self._is_geometric > 0, c_geometric, of_powers)
        weights = self._length_powers[k] * of_powers
        head, coupling, band = link_kernels.tip_blocks_to_arrow(
            weights @ self._stack, self.link.free.size, tables.w, self._transfer[k],
            c_mass * self._platform_mass[k])
        return BandedArrow(head, coupling, band)

    def banded_matrices(self, k: int) -> tuple[BandedArrow, BandedArrow]:
        """(M_q, K_q) at instant k with banded bodies (for the banded solver and the sparse
        modal analysis); the matrices of :meth:`matrices`, and with axial forces K_q includes
        the geometric stiffness K_G, which :meth:`matrices` leaves out."""
        return self.combined(k, 1.0, 0.0), self.combined(k, 0.0, 1.0)

    def _through(self, which: str, X: np.ndarray) -> np.ndarray:
        """The link's matrix ``which`` (M̂ "M", K̂ "K" or a strain recovery matrix by quantity)
        applied over the last axis of X (..., N): (..., rows). Dense BLAS for short links
        (faster up to N ≈ 200, measured), its sparse form (:attr:`LinkModel.sparse`, linear in
        N) for longer ones."""
        link = self.link
        A = {"M": link.M_hat, "K": link.K_hat}.get(which)
        return rows_applied(X, link.recovery[which] if A is None else A,
                            lambda: link.sparse[which], _DENSE_PRODUCT_LIMIT)

    def loads(self, block: int = BLOCK_INSTANTS, instants: slice = slice(None)) -> np.ndarray:
        """Q_q at every instant (or at a slice of ``instants``), (n_t, n_dof), batched
        ``block`` instants at a time, so that the temporaries stay small (see :meth:`load`)."""
        start, stop, _ = instants.indices(len(self._t_node))
        out = np.empty((max(stop - start, 0), self.n_dof))
        for first in range(start, stop, block):
            k = slice(first, min(first + block, stop))
            rows = slice(k.start - start, k.stop - start)
            t, g = self.link.tiled(self._t_node[k]), self.structure.link_load_field[k]
            F = t * self._through("M", t * g)
            for j in range(self.n_terms):
                tj = self.term_scales(j, k)[0]
                F += tj * ((tj * g) @ self.link.shear.M_terms[j].T)
            out[rows, :6] = self.structure.platform_load[k] + np.einsum(
                "tkai,tka->ti", self.structure.transfer[k], F[:, :, self.link.tip])
            out[rows, 6:] = F[:, :, self.link.free].reshape(len(F), -1)
        return out

    def step(self, k: int, damping=None, load: np.ndarray | None = None) -> KedStep:
        """The system at instant k for :func:`elastokin.solve.newmark.integrate`, with Rayleigh
        ``damping`` (or None) folded in and the matrices never formed beyond the blocks."""
        return KedStep(self, k, damping, self.load(k) if load is None else load)

    def link_matrices(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Full-link (M, K), each (n_l, N, N), local frames, at instant k (before constraints):
        the links' own matrices, without the springs of compliant joints; K includes the
        geometric stiffness if the assembler has axial forces."""
        t, s = self.scales(k)
        K = s[:, :, None] * self.link.K_hat * s[:, None, :]
        M = t[:, :, None] * self.link.M_hat * t[:, None, :]
        for j in range(self.n_terms):
            tj, sj = self.term_scales(j, k)
            M = M + tj[:, :, None] * self.link.shear.M_terms[j] * tj[:, None, :]
            K = K + sj[:, :, None] * self.link.shear.K_terms[j] * sj[:, None, :]
        if self.axial_force is not None:
            dpn = self.link.dofs_per_node
            Le = self.structure.element_length[k]
            KG = geometric.geometric_matrix(self.link.kind, self.axial_force[k], Le[:, None])
            for e in range(self.link.n_elements):
                idx = slice(e * dpn, (e + 2) * dpn)
                K[:, idx, idx] += KG[:, e]
        return M, K

    def geometric_link_product(self, zeta: np.ndarray, k: np.ndarray) -> np.ndarray:
        """K_G,m ζ_m of every link at instants k: zeta (len(k), n_l, N) full link vectors, the
        same shape back; zero without axial forces. Element by element, never forming K_G."""
        out = np.zeros_like(zeta, dtype=float)
        if self.axial_force is None:
            return out
        dpn = self.link.dofs_per_node
        geo = self.link.geometric
        g = self.structure.element_length[k][..., None] ** geo.exponent    # (len(k), n_l, 2n)
        for e in range(self.link.n_elements):
            idx = slice(e * dpn, (e + 2) * dpn)
            P = self.axial_force[k, :, e][..., None]
            out[..., idx] += P * g * ((g * zeta[..., idx]) @ geo.Gr.T)
        return out

    def geometric_product(self, q: np.ndarray, k: np.ndarray) -> np.ndarray:
        """K_G,q q at instants k: q (len(k), n_dof), rows (len(k), n_dof) (zero without axial
        forces), through the links like :meth:`product`."""
        k = np.asarray(k)
        y = self.geometric_link_product(self.link_dofs(q, k), k)
        T = self.structure.transfer[k]
        head = np.einsum("tkai,tka->ti", T, y[:, :, self.link.tip])
        return np.concatenate([head, y[:, :, self.link.free].reshape(len(k), -1)], axis=1)

    def link_loads(self, k: int, mass_scale: np.ndarray | None = None) -> np.ndarray:
        """Full-link consistent loads (n_l, N) at instant k: gravity and the rigid-body inertia
        load of paper (6), F_3 = −M_e δ̈_r, in the local frames."""
        t = self.scales(k)[0] if mass_scale is None else mass_scale
        g = self.structure.link_load_field[k]
        F = t * self._through("M", t * g)
        for j in range(self.n_terms if mass_scale is None else 0):
            tj = self.term_scales(j, k)[0]
            F = F + tj * ((tj * g) @ self.link.shear.M_terms[j].T)
        return F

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
        (:func:`elastokin.fe.link_kernels.link_product_along`).
        """
        from . import link_kernels

        if which not in ("M", "K"):
            raise ValueError(f"product: expected which = 'M' or 'K', got {which!r}")
        k = np.asarray(k)
        every = k.shape == (len(self._t_node),) and bool((k == np.arange(len(k))).all())
        pick = (lambda a: a) if every else (lambda a: a[k])   # a whole history: no copies
        tables = self._tables
        mass = which == "M"
        out = link_kernels.link_product_along(
            self.link.tiled(pick(self._t_node if mass else self._s_node)), tables.order,
            tables.M_band if mass else tables.K_band, tables.free_position,
            tables.tip_position, pick(self._transfer),
            pick(self._platform_mass) if mass else np.zeros((0, 6, 6)),
            np.ascontiguousarray(q, dtype=float))
        for j in range(self.n_terms):
            tj, sj = self.term_scales(j, k)
            out += link_kernels.link_product_along(
                np.ascontiguousarray(tj if mass else sj), tables.order,
                (tables.shear.M_band if mass else tables.shear.K_band)[j],
                tables.free_position, tables.tip_position, pick(self._transfer),
                np.zeros((0, 6, 6)), np.ascontiguousarray(q, dtype=float))
        for band in (() if mass else tables.joint_band):
            out += link_kernels.link_product_along(
                np.ones((len(k), self._s_node.shape[1], self.link.n_dof)), tables.order, band,
                tables.free_position, tables.tip_position, pick(self._transfer),
                np.zeros((0, 6, 6)), np.ascontiguousarray(q, dtype=float))
        if not mass and self.axial_force is not None:
            out += self.geometric_product(np.asarray(q, dtype=float), k)
        return out

    def link_dofs(self, q: np.ndarray, k: np.ndarray) -> np.ndarray:
        """Full link vectors ζ (len(k), n_l, N) from system vectors q (len(k), n_dof) at instants k."""
        n_l = self.structure.element_length.shape[1]
        zeta = np.zeros((len(k), n_l, self.link.n_dof))
        zeta[:, :, self.link.free] = q[:, 6:].reshape(len(k), n_l, -1)
        # einsum, not a stack of (3, 6) @ (6, 1) matmuls: those took 5–50 times longer, erratically
        zeta[:, :, self.link.tip] = np.einsum("tlai,ti->tla", self.structure.transfer[k],
                                              q[:, :6])
        return zeta

    def link_end_forces(self, q: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Forces (n_l, 3), fixed frame, that the structure applies on each link at its
        cylinder exit (the clamp reaction) and at its spherical joint (the platform), from the
        link's own stiffness, deformation and load: K_m ζ_m − F_m at those DOF (statics; with
        compliant joints, the springs' forces)."""
        _, K = self.link_matrices(k)
        zeta = self.link_dofs(np.asarray(q)[None], np.array([k]))[0]
        residual = np.einsum("kij,kj->ki", K, zeta) - self.link_loads(k)
        frames = self.structure.frames[k]
        disp = elements.layout(self.link.kind).displacement_dofs
        clamp = np.einsum("kab,kb->ka", frames, residual[:, disp])
        tip = np.einsum("kab,kb->ka", frames, residual[:, self.link.spherical])
        return clamp, tip

    def strains(self, q: np.ndarray, k: np.ndarray, block: int = BLOCK_INSTANTS
                ) -> dict[str, np.ndarray]:
        """u′, v″, w″, φ′ at the stress stations: arrays (len(k), n_l, n_stations), SI units.

        Computed ``block`` instants at a time, so that the link vectors of a long path are
        never all in memory (fresh memory is slow to touch, and a 30,000-step path's link
        vectors are 54 MB)."""
        k = np.asarray(k)
        if len(k) > block:
            out = {}
            for i in range(0, len(k), block):
                part = self.strains(q[i:i + block], k[i:i + block], block)
                for quantity, values in part.items():
                    if quantity not in out:
                        out[quantity] = np.empty((len(k), *values.shape[1:]))
                    out[quantity][i:i + block] = values
            return out
        zeta = self.link_dofs(q, k)
        Le = self.structure.element_length[k]
        requests = list(STRAIN_ORDERS.items())
        if self.link.shear is not None:
            requests += [("shear curvature_v", 2), ("shear curvature_w", 2)]
        out = recovered(self.link, requests, zeta, Le)
        if self.link.shear is not None:
            # Timoshenko curvature θ′ = v″_EB / (1 + Φ) + Φ/(1 + Φ) (θ_b − θ_a)/L_e
            from .timoshenko import shear_parameter

            phi = shear_parameter(self.link.props, self.link.shear.kappa,
                                  self.structure.element_length[k])
            for quantity, field in (("curvature_v", "bending_v"), ("curvature_w", "bending_w")):
                shear = out.pop("shear " + quantity)
                out[quantity] = (out[quantity] + phi[field][..., None] * shear) \
                    / (1.0 + phi[field][..., None])
        return out
