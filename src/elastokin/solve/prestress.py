"""The axial forces of the links along the path, for their geometric (stress) stiffness.

KED superposes a small elastic motion on the nominal (rigid-body) motion and linearises about
it. The prestress that stiffens a link is therefore the axial force of its *nominal* loading:
the gravity and the rigid-body inertia loads of the nominal motion, of the links and of the
platform (docs/model.md §7), carried by the instantaneous structure. It is known before the
integration, instant by instant, as the axial force of the quasi-static solution of the elastic
structure (without geometric stiffness: the effect of K_G on the forces is of second order)::

    u_s(t_k) = K_e(t_k)⁻¹ Q_q(t_k),     P_e(t_k) = E A (u_b − u_a) / L_e     (element e)

with u_a, u_b the axial displacements of the element's nodes (the axial field is linear, so
the force is constant in an element: the mean of the true force over it). The elastic motion
itself does not change P (a linear, prestressed structure): K_G(t) is a known function of time.
"""

from __future__ import annotations

import numpy as np

from ..errors import SingularConfigurationError
from ..fe import elements
from ..fe.system import SystemAssembler
from .compiled import static_states


def static_axial_forces(asm: SystemAssembler) -> np.ndarray:
    """Axial force of every element of every link at every instant of ``asm``'s history.

    Parameters
    ----------
    asm : SystemAssembler
        The elastic assembler (without axial forces) of the case along its path.

    Returns
    -------
    ndarray, shape (n_t, n_l, n_e)
        P_e(t_k), N, tension positive, of the quasi-static solution K_e⁻¹ Q_q under gravity
        and the nominal inertia loads.

    Raises
    ------
    SingularConfigurationError
        The elastic stiffness is not positive definite at some instant.
    """
    if asm.axial_force is not None:
        raise ValueError("static_axial_forces: expected the elastic assembler, without "
                         "axial forces")
    arr = asm.kernel_arrays
    loads = np.ascontiguousarray(asm.loads(), dtype=float)
    U, status = static_states(loads, arr.length_powers, 1.0 - arr.is_mass, arr.stack, arr.n_f,
                              arr.w, arr.transfer)
    if status:
        raise SingularConfigurationError(f"the stiffness is not positive definite at instant "
                                         f"{status - 1}: singular configuration")
    link = asm.link
    n_t = U.shape[0]
    zeta = asm.link_dofs(U, np.arange(n_t))
    u_index = elements.layout(link.kind).index("u")
    u = zeta[..., u_index:link.n_node_dofs:link.dofs_per_node]       # (n_t, n_l, n_nodes)
    EA = link.props.rigidity("axial")
    return EA * np.diff(u, axis=-1) / asm.structure.element_length[..., None]
