"""The elastokin side of each comparison with OpenSees, read from the public solver API: the
matrices and static state of a constant-pose case, the link end forces and the node motion."""

from __future__ import annotations

import numpy as np


def elastokin_at_pose(case):
    """(assembler, M, K, Q, u_static) of a constant-pose case at t = 0 (dense M, K)."""
    from elastokin.solve import case as solver

    poses = solver.nominal_motion(case, np.array([0.0]))
    kin, _ = solver.limb_kinematics(case, poses)
    asm = solver.build_assembler(case, poses, kin)
    M, K = asm.matrices(0)
    Q = asm.load(0)
    return asm, M, K, Q, K.solve(Q)


def elastokin_tip_forces(asm, q, k: int = 0) -> np.ndarray:
    """Force (n_l, 3), fixed frame, that the platform exerts on each link at S_m."""
    return asm.link_end_forces(q, k)[1]


def elastokin_node_motion(asm, q, k: int = 0) -> np.ndarray:
    """Translations and rotations (n_l, n_e + 1, 6), fixed frame, of the link nodes."""
    from elastokin.fe import elements

    lay = elements.layout(asm.link.kind)
    zeta = asm.link_dofs(np.asarray(q)[None], np.array([k]))[0]
    n_l = zeta.shape[0]
    nodes = zeta[:, :asm.link.n_node_dofs].reshape(n_l, asm.link.n_elements + 1,
                                                    lay.dofs_per_node)
    F = asm.structure.frames[k][:, None]                            # (n_l, 1, 3, 3)
    trans = (F @ nodes[..., lay.displacement_dofs, None])[..., 0]
    rot = (F @ nodes[..., lay.angle_dofs, None])[..., 0]
    return np.concatenate([trans, rot], axis=-1)
