"""OpenSeesPy model of the robot with compliant joints (the model option "compliant joints").

The structure is :class:`~elastokin.validation.opensees_model.OpenSeesRobot`'s, built by its
own :meth:`~elastokin.validation.opensees_model.OpenSeesRobot.build`, with two of its joints
made elastic by linear ``zeroLength`` springs of uniaxial ``Elastic`` materials:

* Compliant clamp (cylinder exit C_m, node 0 of link m). The rigid model fixes node 0 in all
  6 DOF. Here a new node at C_m is fixed in all 6 DOF and joined to node 0 by springs of
  stiffness ``clamp_translation`` k_t, N/m, in the translations 1, 2, 3 and
  ``clamp_rotation`` k_r, N·m/rad, in the rotations 4, 5, 6 (fixed axes). A stiffness of
  None is rigid: node 0 itself stays fixed in those directions and gets no spring there.
* Compliant spherical joint S_m. The rigid model ties the link tip T_m to the 3-DOF pin node
  P_m, ``equalDOF(T_m, P_m, 1, 2, 3)``, with P_m tied to the platform's joint node J_m. Here a
  second 3-DOF pin node Q_m at S_m takes the tip's translations, ``equalDOF(T_m, Q_m, 1, 2,
  3)``, and springs of stiffness ``spherical_translation`` k_s, N/m, in 1, 2, 3 join Q_m to
  P_m: the joint force is k_s (u_T − u_J). Rotations stay free (a spherical joint has no
  moment); None is the rigid joint.

All springs are isotropic (the same stiffness in the three directions of a kind), so the
fixed-axis orientation given to each ``zeroLength`` does not matter. No spring adds mass.

Why Q_m rather than a spring from T_m to P_m or J_m: a ``zeroLength`` needs two nodes with the
same number of DOF, so T_m (6) cannot meet P_m (3); a spring T_m → J_m (both 6) would leave
the tip's translations without the row that ``system_matrices`` solves them from; and a new
6-DOF node tied by ``equalDOF(…, 1, 2, 3)`` ends the process under the Lagrange handler (see
:mod:`~elastokin.validation.opensees_model`). With Q_m the
constraints keep their rigid form: Q_m is a pin constrained exactly like P_m, the tip's
translations are still the dependent DOF of its row (their independent coordinates are now
Q_m's), and no free DOF is without stiffness, so the reduced stiffness stays positive
definite and :meth:`~elastokin.validation.opensees_model.OpenSeesRobot.frequencies` solves the
pencil unchanged. The fixed DOF (the new clamp nodes and any rigid directions of node 0) are
the dependent DOF of their own rows, which ``system_matrices`` reads from OpenSees'
``getFixedNodes`` / ``getFixedDOFs``.

A very stiff spherical spring is not a good stand-in for the rigid joint: it joins two free
bodies, and the platform's stiffness is then a difference of terms of size k_s: a relative
round-off of about ε k_s / (m ω_1²) remains (m ω_1², the stiffness the links give the
platform: ~1e7 N/m for the 20 mm section, ~1e3 N/m for 2 mm; measured 2e-6 at k_s = 1e17 and
1e13 N/m). Use None for a rigid joint. The clamp springs hold a fixed node, so they have no
such cancellation.

The springs are added by intercepting two ``ops`` calls of ``build`` (the ``fix`` of each link
root and the ``equalDOF`` of each tip), as the options of
:mod:`~elastokin.validation.opensees_options` do, so every other part of the model is built by
the same code as the rigid one. :func:`spring_cantilever_tip_deflection` builds a single
link through the same interception, for a closed-form check.
"""

from __future__ import annotations

import numpy as np

from .opensees_model import OpenSeesRobot, import_opensees
from .opensees_static import static_step

__all__ = ["compliant_robot_frequencies", "spring_cantilever_tip_deflection"]

#: Tag offsets, within link m's block 1000 (m + 1) + …, of the new clamp node and its spring
#: element (997) and of the link-side pin Q_m and its spring element (996): free in the rigid
#: model, whose link nodes end at 901 and whose J_m and P_m are 999 and 998.
_CLAMP, _LINK_PIN = 997, 996


class _CompliantJoints:
    """``ops`` with the clamps of ``roots`` and the tip-pin ties of ``tips`` made springs.

    Parameters
    ----------
    ops : module
        ``openseespy.opensees``.
    roots : dict
        Root node tag → tag of its new clamp node (also its spring element's tag).
    tips : dict
        (tip node tag, pin node tag) → tag of the new link-side pin (and spring element).
    clamp_translation, clamp_rotation, spherical_translation : float or None
        Spring stiffnesses, N/m, N·m/rad and N/m; None is rigid.
    """

    def __init__(self, ops, roots: dict, tips: dict, clamp_translation, clamp_rotation,
                 spherical_translation):
        self._ops, self._roots, self._tips = ops, roots, tips
        self._clamp = [clamp_translation] * 3 + [clamp_rotation] * 3
        self._spherical = [spherical_translation] * 3

    def _springs(self, tag: int, i_node: int, j_node: int, stiffness) -> None:
        """A ``zeroLength`` ``tag`` with an ``Elastic`` material in each finite direction
        (the global axes: directions 1…6 are the fixed frame's, as in ``fix``)."""
        dirs = [d + 1 for d, k in enumerate(stiffness) if k is not None]
        for d in dirs:      # materials 10·tag + d: unique per element, no bookkeeping
            self._ops.uniaxialMaterial("Elastic", 10 * tag + d, float(stiffness[d - 1]))
        self._ops.element("zeroLength", tag, i_node, j_node,
                          "-mat", *[10 * tag + d for d in dirs], "-dir", *dirs,
                          "-orient", 1.0, 0.0, 0.0, 0.0, 1.0, 0.0)

    def fix(self, tag, *flags):
        if tag not in self._roots or all(k is None for k in self._clamp):
            return self._ops.fix(tag, *flags)
        rigid = [int(k is None) for k in self._clamp]
        if any(rigid):
            self._ops.fix(tag, *rigid)
        clamp = self._roots[tag]
        self._ops.node(clamp, *self._ops.nodeCoord(tag))    # the builder's ndf is 6 here
        self._ops.fix(clamp, 1, 1, 1, 1, 1, 1)
        self._springs(clamp, clamp, tag, self._clamp)

    def equalDOF(self, retained, constrained, *dofs):
        pin = self._tips.get((retained, constrained))
        if pin is None or self._spherical[0] is None:
            return self._ops.equalDOF(retained, constrained, *dofs)
        # built right after P_m, while the builder makes 3-DOF nodes: Q_m is a pin like P_m
        self._ops.node(pin, *self._ops.nodeCoord(constrained))
        self._ops.equalDOF(retained, pin, *dofs)
        self._springs(pin, constrained, pin, self._spherical)

    def __getattr__(self, name):
        return getattr(self._ops, name)


def _checked(value, name: str):
    if value is None:
        return None
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name}: expected a positive finite stiffness or None, got {value!r}")
    return value


def compliant_robot_frequencies(structure, n_elements: int, n_modes: int, *,
                                clamp_translation: float | None,
                                clamp_rotation: float | None,
                                spherical_translation: float | None) -> np.ndarray:
    """Lowest natural frequencies, Hz, of the robot at a fixed pose with compliant joints.

    The model of :class:`~elastokin.validation.opensees_model.OpenSeesRobot` with the springs
    of this module's notes at every link's clamp and spherical joint, solved like
    :meth:`~elastokin.validation.opensees_model.OpenSeesRobot.frequencies` (constraints
    eliminated, inverted pencil). With all three stiffnesses None it is that model exactly.

    Parameters
    ----------
    structure : elastokin.validation.opensees_model.PoseStructure
        The instantaneous structure at the pose.
    n_elements : int
        ``elasticBeamColumn`` elements per link.
    n_modes : int
        Number of frequencies.
    clamp_translation : float or None
        Translational stiffness of each clamp at the cylinder exit, N/m (all three fixed
        directions); None: rigid.
    clamp_rotation : float or None
        Rotational stiffness of each clamp, N·m/rad (all three fixed axes); None: rigid.
    spherical_translation : float or None
        Translational stiffness of each spherical joint between the link tip and the platform,
        N/m; None: rigid. Its rotations are always free.

    Returns
    -------
    ndarray, shape (n_modes,)
        Ascending, Hz.

    Raises
    ------
    ValueError
        A stiffness that is not None, positive and finite.
    """
    stiffness = (_checked(clamp_translation, "clamp_translation"),
                 _checked(clamp_rotation, "clamp_rotation"),
                 _checked(spherical_translation, "spherical_translation"))
    robot = OpenSeesRobot(structure, n_elements)
    n, links = robot.n_elements, range(structure.n_links)
    roots = {robot.node_tag(k, 0): 1000 * (k + 1) + _CLAMP for k in links}
    tips = {(robot.node_tag(k, n), robot.pin_tag(k)): 1000 * (k + 1) + _LINK_PIN for k in links}
    robot.ops = _CompliantJoints(robot.ops, roots, tips, *stiffness)
    return robot.frequencies(n_modes)


def spring_cantilever_tip_deflection(E: float, radius: float, length: float, load: float,
                                     n_elements: int, clamp_translation: float | None,
                                     clamp_rotation: float | None, ops=None) -> float:
    """Static tip deflection, m, of a cantilever on a compliant clamp under a transverse tip
    load, by OpenSees.

    A solid circular Euler–Bernoulli link along x (``elasticBeamColumn``, ``Linear``
    transformation) whose root is clamped through the same interception of ``fix`` as the
    robot's links; the load acts along y at the free tip. The closed form is
    δ = P L³/(3 E I) + P L²/k_r + P/k_t (the terms of a rigid direction vanish).

    Parameters
    ----------
    E : float
        Young's modulus, Pa (G = E/2.6; it only enters torsion, which the load leaves at 0).
    radius : float
        Radius of the solid circular section, m.
    length : float
        Cantilever length L, m.
    load : float
        Tip load P along y, N.
    n_elements : int
        Elements along the cantilever, 1…998 (cubic elements: the deflection is exact for
        any).
    clamp_translation, clamp_rotation : float or None
        Clamp stiffnesses k_t, N/m, and k_r, N·m/rad; None: rigid.
    ops : module, optional
        ``openseespy.opensees``.

    Returns
    -------
    float
        The tip's displacement along y, m.
    """
    if not 1 <= n_elements <= 998:      # nodes 1 … n + 1 below the clamp node 1000
        raise ValueError(f"n_elements: expected 1…998, got {n_elements!r}")
    ops = import_opensees() if ops is None else ops
    A, I = np.pi * radius**2, np.pi * radius**4 / 4.0
    wrapped = _CompliantJoints(ops, {1: 1000}, {},
                               _checked(clamp_translation, "clamp_translation"),
                               _checked(clamp_rotation, "clamp_rotation"), None)
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for j in range(n_elements + 1):
        ops.node(j + 1, length * j / n_elements, 0.0, 0.0)
    wrapped.fix(1, 1, 1, 1, 1, 1, 1)
    ops.geomTransf("Linear", 1, 0.0, 0.0, 1.0)
    for j in range(n_elements):
        ops.element("elasticBeamColumn", j + 1, j + 1, j + 2, A, E, E / 2.6, 2 * I, I, I, 1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(n_elements + 1, 0.0, load, 0.0, 0.0, 0.0, 0.0)
    ops.constraints("Plain")        # only single-point constraints here
    ops.numberer("RCM")
    static_step(ops, "the cantilever")
    deflection = float(ops.nodeDisp(n_elements + 1, 2))
    ops.wipe()
    return deflection
