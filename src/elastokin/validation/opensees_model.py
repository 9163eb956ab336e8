"""OpenSeesPy model of the structure that elastokin analyses at a fixed pose (cross-check).

This module is deliberately outside the solver: it rebuilds the instantaneous structure of
``docs/model.md`` §5–§6 from the case's raw data (joint points, pose, lengths, material,
section) with OpenSees elements and constraints, and never uses elastokin's kinematics, frames, element
matrices or assembly. The elastokin side of each comparison is read from the public solver API
(:func:`elastokin_at_pose`, :func:`elastokin_tip_forces`, :func:`elastokin_node_motion`).

The OpenSees structure at a pose (p, R)
---------------------------------------
* Limb m: S_m = p + R b_m, e_m = (S_m − A_m)/|S_m − A_m|, cylinder exit C_m = A_m + l_o e_m.
  The exposed link C_m → S_m is ``n_elements`` equal ``elasticBeamColumn`` elements (E, G, A,
  J, I_y, I_z of the solid circle; ``-mass ρA -cMass``: the consistent Euler–Bernoulli mass of
  the translations and, in OpenSees 3.7, the torsional inertia ρ·J per unit length, which is
  elastokin's ρ·I_p because J = I_p for a solid circle; no rotary inertia of bending, as in
  elastokin). ``geomTransf Linear`` with vecxz = the link's local z (no geometric stiffness).
* C_m is fixed in all 6 DOF (clamped to the rigid oscillating rod).
* Platform master node B at p. Its mass: ``mass m m m I_xx I_yy I_zz`` when the world inertia
  R I_B Rᵀ is diagonal (the reference circle's orientation); otherwise (an OpenSees nodal
  mass is diagonal) three pairs of point masses μ_k/2 at B ± d v_k on the principal axes v_k,
  carried by ``rigidLink('beam')``, with μ_k d² = tr(I)/2 − I_k, so that they reproduce the
  full tensor exactly, and B keeps the rest of the mass, m − Σμ_k. The weight m g acts at B.
* Spherical joint S_m (translations tied to the platform through the rigid offset, paper
  (10); rotations free: no moment, no torque). OpenSees 3.7.1 has no single constraint for
  this, and the obvious ones are wrong:
    - ``rigidLink('bar', B, T)`` sets u_T = u_B *without* the offset Δθ × (S_m − p)
      (RigidRod.cpp: C_cr = I on the translations); the platform rotations then have no
      stiffness at all and the static system is singular;
    - ``rigidLink('beam', B, T)`` ties the rotations too (a moment connection);
    - chaining ``rigidLink('beam', B, J)`` and ``equalDOF(J, T, 1, 2, 3)`` under the
      Transformation handler is accepted but silently drops the offset (checked on a
      two-node model) or is singular;
    - the Lagrange handler exits the Python process ("ConstrainedDOFs size != Lagrange size")
      for any constraint that does not constrain *all* DOF of its constrained node, so
      ``equalDOF(J, T, 1, 2, 3)`` is impossible there too.
  What works, exactly: under the Lagrange handler, a 6-DOF node J_m at S_m carried by the
  platform, ``rigidLink('beam', B, J_m)`` (u_J = Δp + Δθ × (S_m − p), small rotations), and a
  3-DOF pin node P_m at S_m that is fully constrained twice, ``equalDOF(J_m, P_m, 1, 2, 3)``
  and ``equalDOF(T_m, P_m, 1, 2, 3)``, with T_m the link's tip node: so u_T = u_J and the
  rotations of T_m stay free. The multipliers are the joint forces.
* Gravity: the links' weight as ``-beamUniform`` element loads ρA g in the element's local
  axes (OpenSees' fixed-end forces = the consistent loads of a uniform load); the platform's
  weight m g at B.

Natural frequencies are not computed with ``ops.eigen`` (it ends the process under the
Lagrange handler, see :meth:`OpenSeesRobot.frequencies`): OpenSees assembles K and M
(``GimmeMCK``/``printA``), the constraint rows that OpenSees built are solved for the
dependent DOF, and the reduced pencil is solved with LAPACK.

Local frames and node numbering are this module's own; results are compared as fixed-frame
vectors (or, for the hermite3 matrices, mapped onto elastokin's DOF with
:func:`elastokin_dof_map`).
"""

from __future__ import annotations

import ctypes
import importlib.util
import os
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from .elastokin_side import elastokin_at_pose, elastokin_node_motion, elastokin_tip_forces
from .opensees_static import static_step
from .poses import (
    CIRCLE_POSES,
    PoseStructure,
    case_at_pose,
    case_with_pose,
    pose_structure,
    reference_config,
    rotation_xyz,
)

__all__ = [
    "CIRCLE_POSES",
    "ConstrainedSystem",
    "OpenSeesRobot",
    "PoseStructure",
    "case_at_pose",
    "case_with_pose",
    "elastokin_at_pose",
    "elastokin_dof_map",
    "elastokin_node_motion",
    "elastokin_tip_forces",
    "import_opensees",
    "pose_structure",
    "reference_config",
    "rotation_xyz",
    "single_threaded_blas",
]

_BUNDLED_LIBS = ("libquadmath.so.0", "libgfortran.so.4", "libblas.so.3", "liblapack.so.3")


def import_opensees():
    """``openseespy.opensees``, imported so that it works on a bare Debian image.

    The 3.7.1 Linux wheel's bundled ``liblapack.so.3`` does not find its bundled
    ``libblas.so.3`` (no RUNPATH) when the system has no BLAS, and ``openseespy.opensees``
    then fails with "Failed to import openseespy on Linux". If the plain import fails, the
    bundled libraries are pre-loaded with ``RTLD_GLOBAL`` and the import is retried.

    Raises
    ------
    ImportError
        openseespy is not installed, or cannot be loaded even with its bundled libraries
        (the message says why).
    """
    try:
        import openseespy.opensees as ops
        return ops
    except ImportError:
        raise
    except RuntimeError as first:  # the wheel's own wrapper turns the load error into this
        spec = importlib.util.find_spec("openseespylinux")
        if spec is None or spec.origin is None:
            raise ImportError(f"openseespy: {first}") from None
        libdir = os.path.join(os.path.dirname(spec.origin), "lib")
        try:
            for name in _BUNDLED_LIBS:
                path = os.path.join(libdir, name)
                if os.path.exists(path):
                    ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
            import openseespy.opensees as ops
        except (OSError, RuntimeError, ImportError) as exc:
            raise ImportError(f"openseespy cannot be loaded ({first}; with its bundled "
                              f"libraries pre-loaded: {exc}); install libblas3 liblapack3")\
                from None
        return ops


@contextmanager
def single_threaded_blas():
    """Run the block with the loaded OpenBLAS libraries (numpy's, scipy's) on one thread.

    The cross-check's dense problems are small (≤ ~700 unknowns), where threads gain nothing;
    on a loaded 2-core machine two OpenBLAS threads made them up to 100 times slower
    (``eigh`` of a 471 × 471 pencil: 0.02 s on one thread, 2.7–4.7 s on two). A no-op where
    no OpenBLAS is found (or without /proc).
    """
    handles = []
    try:
        with open("/proc/self/maps") as maps:
            paths = sorted({line.split()[-1] for line in maps
                            if "openblas" in line.lower() and ".so" in line})
    except OSError:
        paths = []
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for prefix in ("scipy_openblas", "openblas"):
            for suffix in ("64_", ""):
                get = getattr(lib, f"{prefix}_get_num_threads{suffix}", None)
                put = getattr(lib, f"{prefix}_set_num_threads{suffix}", None)
                if get is not None and put is not None:
                    handles.append((put, get()))
                    put(1)
                    break
            else:
                continue
            break
    try:
        yield
    finally:
        for put, n in handles:
            put(n)


def _link_axes(direction: np.ndarray) -> np.ndarray:
    """This module's local axes (3, 3), rows x, y, z, of a link along ``direction``.

    vecxz = global Z (global Y if the link is within ~25° of Z); OpenSees then takes
    y = vecxz × x, z = x × y, which is what is returned (and checked against OpenSees).
    """
    x = direction / np.linalg.norm(direction)
    vecxz = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = np.cross(vecxz, x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    return np.array([x, y, z])


@dataclass(frozen=True)
class StaticResult:
    """OpenSees static solution under gravity (fixed frame).

    platform : (6,) (Δp, Δθ) of B.
    tip_force : (n_l, 3) force the platform exerts on link m at S_m (= the link's end force
        at its tip node, OpenSees ``eleForce`` of the last element), N.
    node_motion : (n_l, n_e + 1, 6) translations and rotations of the link nodes, C_m → S_m.
    """

    platform: np.ndarray
    tip_force: np.ndarray
    node_motion: np.ndarray


@dataclass(frozen=True)
class ConstrainedSystem:
    """OpenSees' assembled K, M on its nodal equations and u = Z u_I (see
    :meth:`OpenSeesRobot.system_matrices`); ``labels[i]`` = (node tag, DOF 0…5) of u_I[i]."""

    K: np.ndarray
    M: np.ndarray
    Z: np.ndarray
    labels: list

    def reduced(self) -> tuple[np.ndarray, np.ndarray]:
        """(Zᵀ K Z, Zᵀ M Z), symmetrized."""
        Kr, Mr = self.Z.T @ self.K @ self.Z, self.Z.T @ self.M @ self.Z
        return 0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T)


class OpenSeesRobot:
    """The OpenSees model of a :class:`PoseStructure` with ``n_elements`` per link.

    Each analysis method wipes the OpenSees domain and rebuilds the model, so calls are
    independent (OpenSees has one global domain per process).
    """

    PLATFORM = 1

    def __init__(self, structure: PoseStructure, n_elements: int, ops=None):
        self.s = structure
        self.n_elements = int(n_elements)
        if not 1 <= self.n_elements <= 900:
            raise ValueError(f"n_elements: expected 1…900 (node tags), got {n_elements!r}")
        self.ops = import_opensees() if ops is None else ops
        I = structure.platform_inertia
        off = I - np.diag(np.diag(I))
        self.diagonal_inertia = bool(np.abs(off).max() <= 1e-14 * np.abs(np.diag(I)).max())
        self.axes = np.array([_link_axes(S - C) for C, S in zip(structure.exits,
                                                                  structure.joints)])

    # --- tags ------------------------------------------------------------------------------
    @staticmethod
    def node_tag(link: int, j: int) -> int:
        """Node j (0 = cylinder exit … n_e = tip T_m) of link ``link`` (0-based)."""
        return 1000 * (link + 1) + j + 1

    @staticmethod
    def joint_tag(link: int) -> int:
        """The platform-carried joint node J_m."""
        return 1000 * (link + 1) + 999

    @staticmethod
    def pin_tag(link: int) -> int:
        """The 3-DOF pin node P_m of the spherical joint."""
        return 1000 * (link + 1) + 998

    @staticmethod
    def element_tag(link: int, j: int) -> int:
        return 1000 * (link + 1) + j + 1

    #: Tags of the platform's point masses (non-diagonal world inertia only).
    INERTIA_NODES = tuple(range(11, 17))
    #: Half-distance between the point masses of a pair, m.
    INERTIA_ARM = 1.0

    def _platform_mass(self) -> None:
        ops, s = self.ops, self.s
        B, m = self.PLATFORM, s.platform_mass
        if self.diagonal_inertia:
            ops.mass(B, m, m, m, *np.diag(s.platform_inertia))
            return
        moments, axes = np.linalg.eigh(s.platform_inertia)
        mu = (0.5 * moments.sum() - moments) / self.INERTIA_ARM**2     # μ_k, kg
        if mu.min() < 0 or mu.sum() >= m:
            raise ValueError("OpenSeesRobot: cannot represent the platform inertia by point "
                             "masses (not a physical inertia tensor, or INERTIA_ARM too short)")
        ops.mass(B, *([m - mu.sum()] * 3), 0.0, 0.0, 0.0)
        tags = iter(self.INERTIA_NODES)
        for k in range(3):
            for sign in (1.0, -1.0):
                tag = next(tags)
                ops.node(tag, *(s.position + sign * self.INERTIA_ARM * axes[:, k]))
                ops.mass(tag, *([0.5 * mu[k]] * 3), 0.0, 0.0, 0.0)
                ops.rigidLink("beam", B, tag)

    # --- model -----------------------------------------------------------------------------
    def build(self, *, gravity: bool = False, platform_load=None,
              time_series: str = "Linear") -> None:
        """Wipe and build the model, with the gravity loads and/or a platform load (6,)."""
        ops, s, n = self.ops, self.s, self.n_elements
        ops.wipe()
        ops.model("basic", "-ndm", 3, "-ndf", 6)
        B = self.PLATFORM
        ops.node(B, *s.position)
        m = s.platform_mass
        self._platform_mass()
        A, Iyz, J = s.area, s.second_moment, s.polar_moment
        for k in range(s.n_links):
            C, S = s.exits[k], s.joints[k]
            for j in range(n + 1):
                ops.node(self.node_tag(k, j), *(C + (S - C) * j / n))
            ops.fix(self.node_tag(k, 0), 1, 1, 1, 1, 1, 1)
            ops.geomTransf("Linear", k + 1, *self.axes[k][2])
            for j in range(n):
                ops.element("elasticBeamColumn", self.element_tag(k, j), self.node_tag(k, j),
                            self.node_tag(k, j + 1), A, s.E, s.G, J, Iyz, Iyz, k + 1,
                            "-mass", s.rho * A, "-cMass")
            ops.node(self.joint_tag(k), *S)
            ops.rigidLink("beam", B, self.joint_tag(k))
            ops.model("basic", "-ndm", 3, "-ndf", 3)
            ops.node(self.pin_tag(k), *S)
            ops.equalDOF(self.joint_tag(k), self.pin_tag(k), 1, 2, 3)
            ops.equalDOF(self.node_tag(k, n), self.pin_tag(k), 1, 2, 3)
            ops.model("basic", "-ndm", 3, "-ndf", 6)
        if gravity or platform_load is not None:
            ops.timeSeries(time_series, 1)
            ops.pattern("Plain", 1, 1)
            load = np.zeros(6)
            if gravity:
                load[:3] += m * s.gravity
                for k in range(s.n_links):
                    w = s.rho * A * (self.axes[k] @ s.gravity)      # local (x, y, z)
                    tags = [self.element_tag(k, j) for j in range(n)]
                    ops.eleLoad("-ele", *tags, "-type", "-beamUniform", w[1], w[2], w[0])
            if platform_load is not None:
                load += np.asarray(platform_load, float)
            ops.load(B, *load)
        ops.constraints("Lagrange")
        ops.numberer("RCM")

    def check_axes(self) -> float:
        """Largest difference between this module's link axes and OpenSees' own (built model)."""
        worst = 0.0
        for k in range(self.s.n_links):
            for j in range(self.n_elements):
                tag = self.element_tag(k, j)
                got = np.array([self.ops.eleResponse(tag, name)
                                for name in ("xaxis", "yaxis", "zaxis")])
                worst = max(worst, np.abs(got - self.axes[k]).max())
        return worst

    # --- analyses --------------------------------------------------------------------------
    def static_gravity(self) -> StaticResult:
        """Linear static solution under gravity."""
        ops = self.ops
        self.build(gravity=True)
        static_step(ops, "the robot under gravity")
        return self._static_result()

    def _static_result(self) -> StaticResult:
        ops, n = self.ops, self.n_elements
        platform = np.array(ops.nodeDisp(self.PLATFORM))
        tip = np.array([ops.eleForce(self.element_tag(k, n - 1))[6:9]
                        for k in range(self.s.n_links)])
        nodes = np.array([[ops.nodeDisp(self.node_tag(k, j)) for j in range(n + 1)]
                          for k in range(self.s.n_links)])
        return StaticResult(platform, tip, nodes)

    def system_matrices(self, rebuild: bool = True) -> ConstrainedSystem:
        """OpenSees' assembled K and M and the basis Z of its constrained motions.

        OpenSees assembles the system (``integrator GimmeMCK``, ``printA``) under the
        Lagrange handler: [[K, Gᵀ], [G, 0]] with G the rows of the clamps and of the
        rigidLink/equalDOF objects of the joints, as OpenSees built them. The nodal equations
        are those of ``nodeDOFs``, the rest are the multipliers. G u = 0 is solved exactly for
        the dependent DOF (the fixed DOF, joint nodes J_m, pins P_m, tip translations, the
        platform's point masses if any):
        u = Z u_I, with u_I the platform's 6 DOF, the interior link nodes and the tip
        rotations, in OpenSees' equation order (``labels``).
        """
        ops = self.ops
        if rebuild:     # else: the tangent of the model's current (e.g. prestressed) state
            self.build()
        ops.system("FullGeneral")
        ops.test("NormDispIncr", 1e-12, 1)
        ops.algorithm("Linear")
        out = {}
        for name, coefficients in (("K", (0.0, 0.0, 1.0)), ("M", (1.0, 0.0, 0.0))):
            ops.integrator("GimmeMCK", *coefficients)
            if name == "K":
                ops.analysis("Transient")
            ops.analyze(1, 0.0)     # forms the matrix; the solve with M fails (massless DOF)
            n = ops.systemSize()
            out[name] = np.array(ops.printA("-ret"), float).reshape(n, n)
        owner = {}
        for tag in ops.getNodeTags():
            for dof, eq in enumerate(ops.nodeDOFs(tag)):
                if eq >= 0:
                    owner[eq] = (tag, dof)
        nodal = np.array(sorted(owner))
        multipliers = np.setdiff1d(np.arange(n), nodal)
        G = out["K"][np.ix_(multipliers, nodal)]
        if np.abs(out["M"][np.ix_(multipliers, nodal)] - G).max() != 0.0:
            raise RuntimeError("OpenSees: the constraint rows differ between K and M")
        position = {eq: i for i, eq in enumerate(nodal)}
        dependent = [ops.nodeDOFs(tag)[dof - 1] for tag in ops.getFixedNodes()
                     for dof in ops.getFixedDOFs(tag)]
        if not self.diagonal_inertia:
            for tag in self.INERTIA_NODES:
                dependent += ops.nodeDOFs(tag)
        for k in range(self.s.n_links):
            dependent += ops.nodeDOFs(self.joint_tag(k)) + ops.nodeDOFs(self.pin_tag(k))
            dependent += ops.nodeDOFs(self.node_tag(k, self.n_elements))[:3]
        dep = np.array([position[eq] for eq in dependent])
        ind = np.setdiff1d(np.arange(nodal.size), dep)
        if dep.size != multipliers.size:
            raise RuntimeError(f"OpenSees: {multipliers.size} constraint rows for {dep.size} "
                               "dependent DOF")
        Z = np.zeros((nodal.size, ind.size))
        Z[ind, np.arange(ind.size)] = 1.0
        Z[dep] = -np.linalg.solve(G[:, dep], G[:, ind])
        if np.abs(G @ Z).max() > 1e-12 * np.abs(G).max():
            raise RuntimeError("OpenSees: the constraint elimination is not exact")
        labels = [owner[nodal[i]] for i in ind]
        return ConstrainedSystem(out["K"][np.ix_(nodal, nodal)], out["M"][np.ix_(nodal, nodal)],
                                 Z, labels)

    def frequencies(self, n_modes: int) -> np.ndarray:
        """Lowest ``n_modes`` natural frequencies, Hz, of OpenSees' constrained K, M.

        Not ``ops.eigen``: the joint needs the Lagrange handler (see the module notes), and
        OpenSees 3.7.1's ``eigen`` under Lagrange ends the Python process
        ("DOF_Group::setNodeAccel: 0 Node Pointer"); with the Penalty handler it is off by
        1e-5 … 0.4 depending on the penalty. The reduced pencil Zᵀ K Z, Zᵀ M Z is solved
        inverted, as the largest μ = 1/ω² of (Zᵀ M Z) x = μ (Zᵀ K Z) x: the reduced matrices
        are badly scaled (axial against bending stiffness), and the direct solve loses
        ~1e-7 … 1e-5 of the lowest frequency of the 2 mm section to round-off, while the
        inverted one is accurate to ~1e-12 relative for the lowest modes.
        """
        import scipy.linalg

        Kr, Mr = self.system_matrices().reduced()
        n = Kr.shape[0]
        mu = scipy.linalg.eigh(Mr, Kr, eigvals_only=True, subset_by_index=[n - n_modes, n - 1])
        return np.sort(1.0 / np.sqrt(mu)) / (2 * np.pi)

    def step_response(self, force, dt: float, n_steps: int, *, beta: float = 0.25,
                      gamma: float = 0.5, rayleigh: tuple[float, float] = (0.0, 0.0)):
        """Newmark history (n_steps + 1, 6) of B's displacement under a platform load (6,)
        applied suddenly (constant from the first step on) to the structure at rest.

        OpenSees starts from zero acceleration (no a_0 = M⁻¹ F at t = 0).
        """
        ops = self.ops
        self.build(platform_load=force, time_series="Constant")
        a, b = rayleigh
        if a or b:
            ops.rayleigh(a, b, 0.0, 0.0)
        ops.system("FullGeneral")
        ops.test("NormDispIncr", 1e-12, 6)
        ops.algorithm("Linear", "-factorOnce")      # constant matrices: factor K̂ once
        ops.integrator("Newmark", gamma, beta)
        ops.analysis("Transient")
        out = np.zeros((n_steps + 1, 6))
        for k in range(1, n_steps + 1):
            if ops.analyze(1, dt) != 0:
                raise RuntimeError(f"OpenSees transient analysis failed at step {k}")
            out[k] = ops.nodeDisp(self.PLATFORM)
        return out


def elastokin_dof_map(asm, system: ConstrainedSystem, robot: OpenSeesRobot,
                      k: int = 0) -> np.ndarray:
    """P with u_I(OpenSees) = P q(elastokin), for the ``hermite3`` element at the same mesh.

    Both models then have the same unknowns: the platform's (Δp, Δθ), the interior link nodes
    and the tip rotations; elastokin's link DOF are in the link frame
    (``asm.structure.frames``), OpenSees' in the fixed frame. So Pᵀ (Zᵀ K Z) P is OpenSees'
    stiffness in elastokin's coordinates.
    """
    from elastokin.fe import elements

    if asm.link.kind != "hermite3" or asm.link.n_elements != robot.n_elements:
        raise ValueError("elastokin_dof_map: only for hermite3 at the same mesh")
    dpn = elements.layout("hermite3").dofs_per_node
    frames = asm.structure.frames[k]
    n_free = asm.link.free.size
    column = {}                                  # (link, node, local dof) -> elastokin column
    for m in range(frames.shape[0]):
        for f, full in enumerate(asm.link.free):
            column[m, full // dpn, full % dpn] = 6 + m * n_free + f
    tag_of = {robot.node_tag(m, j): (m, j) for m in range(frames.shape[0])
              for j in range(robot.n_elements + 1)}
    P = np.zeros((len(system.labels), asm.n_dof))
    for row, (tag, dof) in enumerate(system.labels):
        if tag == robot.PLATFORM:
            P[row, dof] = 1.0
            continue
        m, j = tag_of[tag]
        base = 0 if dof < 3 else 3               # translations / rotations of the node
        for i in range(3):                       # world component a = dof - base
            P[row, column[m, j, base + i]] = frames[m][dof - base, i]
    return P
