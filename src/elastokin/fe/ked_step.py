"""The KED system at one instant as :func:`elastokin.solve.newmark.integrate` asks for it: the
effective matrix of a Newmark step and the products of the mass, damping and stiffness with
the state, through the links, never formed beyond their blocks."""

from __future__ import annotations

import numpy as np

from .arrow import BandedArrow


class KedStep:
    """The KED system at one instant in the :class:`~elastokin.solve.newmark.StepSystem` protocol.

    ``effective`` builds c_M M + c_C C + c_K K as one :class:`BandedArrow` from the stacked
    reference blocks (:meth:`~elastokin.fe.system.SystemAssembler.combined`), which the banded kernels factor and
    solve; ``apply`` multiplies through the links (ζ = G q, y = Gᵀ A ζ) without forming a
    matrix, in one kernel call (:func:`elastokin.fe.link_kernels.link_products`).
    ``assembler`` is the :class:`~elastokin.fe.system.SystemAssembler` that made it.
    """

    def __init__(self, assembler, k: int, damping, load: np.ndarray):
        self.asm, self.k, self.load = assembler, k, load
        self.a, self.b = (0.0, 0.0) if damping is None else (damping.a, damping.b)

    def effective(self, c_mass: float, c_damping: float, c_stiffness: float) -> BandedArrow:
        # the Rayleigh damping is of the elastic stiffness: K_G enters with c_stiffness only
        return self.asm.combined(self.k, c_mass + c_damping * self.a,
                                 c_stiffness + c_damping * self.b, c_stiffness)

    def apply(self, x_mass, x_damping, x_stiffness) -> np.ndarray:
        from . import link_kernels

        zero = np.zeros(self.load.size)
        xm = zero if x_mass is None else np.ascontiguousarray(x_mass, dtype=float)
        xd = zero if x_damping is None else np.ascontiguousarray(x_damping, dtype=float)
        xk = zero if x_stiffness is None else np.ascontiguousarray(x_stiffness, dtype=float)
        asm, k = self.asm, self.k
        tables = asm._tables
        t, s = asm.scales(k)
        y = link_kernels.link_products(t, s, tables.order, tables.M_band,
                                       tables.K_band, tables.free_position, tables.tip_position,
                                       asm._transfer[k], asm._platform_mass[k], xm, xd, xk,
                                       self.a, self.b)
        for j in range(asm.n_terms):
            tj, sj = asm.term_scales(j, k)
            y = y + link_kernels.link_products(
                np.ascontiguousarray(tj), np.ascontiguousarray(sj), tables.order,
                tables.shear.M_band[j], tables.shear.K_band[j], tables.free_position,
                tables.tip_position, asm._transfer[k], np.zeros((6, 6)), xm, xd, xk,
                self.a, self.b)
        for band in tables.joint_band:
            # the springs: stiffness only, scale 1 (they do not depend on the element length):
            # b K_J x_damping + K_J x_stiffness, in the order of the compiled loop
            def spring(x, band=band):
                return link_kernels.link_product_along(
                    np.ones((1, *s.shape)), tables.order, band, tables.free_position,
                    tables.tip_position, asm._transfer[k][None], np.zeros((0, 6, 6)),
                    x[None])[0]

            if x_damping is not None and self.b != 0.0:
                y = y + self.b * spring(xd)
            if x_stiffness is not None:
                y = y + spring(xk)
        if asm.axial_force is not None and x_stiffness is not None:
            y = y + asm.geometric_product(xk[None], np.array([k]))[0]
        return y
