"""Compliant joints: linear springs where a link meets the cylinder and the platform.

The paper's links are clamped to the cylinder's rod at the cylinder exit C_m and pinned to the
platform at the spherical joint S_m, both rigid. A real rod guide and a real ball joint give a
little: here each constrained direction of a joint may instead be a spring (a ``zeroLength``
element in OpenSees' terms),

* the **clamp**: the link's node 0 displacement (u, v, w) tied to the cylinder's rod by a
  translational spring k_ct (N/m; one value, or an axial one along the link and a lateral one
  across it) and its rotation (φ, θ_y, θ_z) by an isotropic rotational spring k_cr (N·m/rad);
* the **spherical joint**: the displacement of the link's tip node tied to the platform point
  S_m by a translational spring k_st (N/m), isotropic. Its rotations stay free (it is still a
  spherical joint: no moment, no torque), so the link's end stays moment-free.

A spring of stiffness k between DOF a and b stores ½ k (ζ_a − ζ_b)²; to the cylinder's rod
(the rigid-body motion, which the link's elastic coordinates are relative to) it is ½ k ζ_a².
With a compliant spherical joint the link vector gains a *joint node*: three displacement
entries (local u, v, w, no mass, no beam stiffness) after the node DOF, tied to the platform
by the tip transfer (paper (10)) in place of the tip node itself, which becomes free. The
springs do not depend on the element length, so they are one constant term of the stiffness.
Every stiffness left at None is the rigid joint of the paper's model, which the springs recover
as they stiffen (``tests/test_joints.py``).
"""

from __future__ import annotations

import numpy as np

from ..model.joints import JointStiffness

__all__ = ["joint_matrix"]


def joint_matrix(joints: JointStiffness, n_dof: int, displacement: np.ndarray,
                 angle: np.ndarray, tip: np.ndarray, joint_node: np.ndarray) -> np.ndarray:
    """The springs' stiffness matrix (n_dof, n_dof) on a link vector, N/m and N·m/rad.

    Parameters
    ----------
    joints : JointStiffness
    n_dof : int
        Size of the link vector (with the joint node, if any).
    displacement, angle : ndarray of int, shape (3,)
        Indices of node 0's displacement (u, v, w) and rotation (φ, θ_y, θ_z).
    tip : ndarray of int, shape (3,)
        Indices of the tip node's displacement (u, v, w).
    joint_node : ndarray of int, shape (3,) or (0,)
        Indices of the joint node's (u, v, w) (empty with a rigid spherical joint).
    """
    K = np.zeros((n_dof, n_dof))
    if joints.clamp_translation is not None:
        axial, lateral = joints.clamp_axial_lateral          # u along the link; v, w across
        K[displacement, displacement] += np.array([axial, lateral, lateral])
    if joints.clamp_rotation is not None:
        K[angle, angle] += joints.clamp_rotation
    if joints.spherical_translation is not None:
        k = joints.spherical_translation
        K[tip, tip] += k
        K[joint_node, joint_node] += k
        K[tip, joint_node] -= k
        K[joint_node, tip] -= k
    return K
