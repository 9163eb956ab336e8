"""Mode shapes of the instantaneous structure and the robot's geometry, as a dataset.

At each requested instant the lowest modes of (K_q − ω² M_q) A = 0 (paper (16),
:func:`elastokin.solve.modal.natural_frequencies`) are mapped from the generalized coordinates
h_q = [h_0, x_1, …, x_5] onto what one can draw: the platform's translation Δp and small rotation
Δθ, and the deflection of each link's centre line at its stations, both in the fixed frame.

Normalisation. A mode's amplitude is arbitrary. Each shape φ is scaled so that the point of the
robot that moves most (a link station or the platform's reference point B) moves by 1, and its
sign so that this largest displacement has a positive largest component; the shape is then
dimensionless (displacement per unit displacement of that point) and its platform rotation in
rad/m. With this normalisation the modal mass is m_i = φ_iᵀ M_q φ_i (kg) and the modal stiffness
k_i = ω_i² m_i (N/m): a mode vibrating with the largest amplitude η (m) carries the kinetic
energy ½ m_i η̇². The share of that kinetic energy in the platform,
φ_pᵀ M_0 φ_p / φᵀ M_q φ (M_0 = diag(m I, R I_B Rᵀ), the ω² of both sides cancelling), and in
each link, ζ_mᵀ M_m ζ_m / φᵀ M_q φ, sum to one.

The dataset also holds the undeformed robot at each instant (base joints, cylinder exits,
spherical joints, the links' centre lines at the stations, B), so that a figure or a VTK file
needs nothing else (:mod:`elastokin.present.robot`).
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timezone

import numpy as np
import xarray as xr

from .._version import __version__
from ..errors import ConfigError
from ..fe.recovery import station_deflection
from ..fe.system import SystemAssembler
from ..model.config import Case
from ..model.motion import limb_kinematics, nominal_motion
from .case import build_assembler
from .dataset import CONVENTIONS
from .modal import UncoupledBlocks, natural_frequencies
from .ranges import check_range

NORMALISATION = (
    "each mode scaled so that the point of the robot that moves most (a link station or the "
    "platform reference point B) moves by 1, with the largest component of that displacement "
    "positive; modal mass = phi' M_q phi of that shape")


@dataclass(frozen=True, eq=False)
class ModalAnalysis:
    """The modes of a case at some instants, in generalized coordinates, with the structure.

    Shapes: n_t instants, n_m modes, n DOF.
    """

    time: np.ndarray           # (n_t,) s
    frequency: np.ndarray      # (n_t, n_m) Hz
    vectors: np.ndarray        # (n_t, n, n_m) mode shapes, M-orthonormal: Φᵀ M_q Φ = I
    assembler: SystemAssembler
    kinematics: object         # elastokin.model.kinematics.LimbKinematics at the instants
    platform_position: np.ndarray   # (n_t, 3) B, m


def instantaneous_structures(case: Case, times) -> tuple:
    """(poses, limb kinematics, :class:`SystemAssembler`) of ``case`` at the instants ``times``
    (s), refused outside the workspace."""
    poses = nominal_motion(case, np.atleast_1d(np.asarray(times, float)))
    kin = limb_kinematics(case, poses)[0]
    assembler = build_assembler(case, poses, kin)
    check_range(case.settings, assembler, poses, 0, f"t = {poses.time[0]:.4g} s")
    return poses, kin, assembler


def modal_analysis(case: Case, times, n_modes: int, structures: tuple | None = None
                   ) -> ModalAnalysis:
    """The lowest ``n_modes`` modes of ``case`` at the instants ``times`` (s), M-orthonormal
    (``structures``: those of :func:`instantaneous_structures` at ``times``, if already built).

    Raises
    ------
    ConfigError
        ``n_modes`` outside 1 … the model's number of DOF.
    WorkspaceError
        An instant outside the workspace.
    SingularConfigurationError
        A stiffness or mass matrix that is not positive definite.
    """
    times = np.atleast_1d(np.asarray(times, float))
    poses, kin, assembler = structures or instantaneous_structures(case, times)
    if not 1 <= n_modes <= assembler.n_dof:
        raise ConfigError(f"n_modes: expected 1…{assembler.n_dof} (the model's DOF), "
                          f"got {n_modes!r}")
    freq = np.empty((times.size, n_modes))
    vectors = np.empty((times.size, assembler.n_dof, n_modes))
    blocks = UncoupledBlocks()
    for k, t in enumerate(times):
        M, K = assembler.banded_matrices(k)
        freq[k], vectors[k] = natural_frequencies(K, M, n_modes, modes=True,
                                                  where=f"t = {t:.4g} s", blocks=blocks)
    return ModalAnalysis(times, freq, vectors, assembler, kin, poses.position)


def _normalised(analysis: ModalAnalysis, k: int):
    """The shapes at instant k scaled to a unit largest displacement: (Φ scaled (n, n_m),
    link deflection (n_m, n_l, n_s, 3), scale factors (n_m,))."""
    phi = analysis.vectors[k]
    n_m = phi.shape[1]
    links = station_deflection(analysis.assembler, phi.T, np.full(n_m, k))
    moving = np.concatenate([links.reshape(n_m, -1, 3), phi.T[:, None, :3]], axis=1)
    size = np.linalg.norm(moving, axis=-1)
    most = size.argmax(axis=1)
    largest = moving[np.arange(n_m), most]
    sign = np.sign(largest[np.arange(n_m), np.abs(largest).argmax(axis=1)])
    factor = sign / size[np.arange(n_m), most]
    return phi * factor, links * factor[:, None, None, None], factor


def energy_shares(assembler: SystemAssembler, phi: np.ndarray, k: int):
    """Kinetic-energy split of the shapes ``phi`` (n, n_m) at instant k: (modal mass φᵀ M_q φ
    (n_m,), platform share (n_m,), link shares (n_m, n_l)); the shares sum to one."""
    n_m = phi.shape[1]
    M0 = assembler.structure.platform_mass[k]
    platform = np.einsum("im,ij,jm->m", phi[:6], M0, phi[:6])
    zeta = assembler.link_dofs(phi.T, np.full(n_m, k))
    M_links = assembler.link_matrices(k)[0]
    links = np.einsum("mli,lij,mlj->ml", zeta, M_links, zeta)
    total = platform + links.sum(axis=1)
    return total, platform / total, links / total[:, None]


def _var(dims, data, units, long_name, **attrs):
    return dims, np.asarray(data), {"units": units, "long_name": long_name, **attrs}


def to_modes_dataset(case: Case, analysis: ModalAnalysis) -> xr.Dataset:
    """The self-describing dataset of a :class:`ModalAnalysis` (see the module notes)."""
    mech, asm, kin = case.mechanism, analysis.assembler, analysis.kinematics
    n_t, n_m = analysis.frequency.shape
    n_l, n_s = len(mech.limbs), asm.link.station_fraction.size
    translation, rotation = np.empty((n_t, n_m, 3)), np.empty((n_t, n_m, 3))
    deflection = np.empty((n_t, n_m, n_l, n_s, 3))
    mass, platform, links = np.empty((n_t, n_m)), np.empty((n_t, n_m)), np.empty((n_t, n_m, n_l))
    for k in range(n_t):
        phi, deflection[k], _ = _normalised(analysis, k)
        translation[k], rotation[k] = phi[:3].T, phi[3:6].T
        mass[k], platform[k], links[k] = energy_shares(asm, phi, k)
    stiffness = (2 * np.pi * analysis.frequency) ** 2 * mass

    l_o = mech.cylinder_length
    exposed = kin.length - l_o
    along = l_o + exposed[..., None] * asm.link.station_fraction          # (n_t, n_l, n_s)
    centre_line = mech.base_points[None, :, None] + along[..., None] * kin.direction[:, :, None]
    shape = "shape normalised to a unit largest displacement"
    data_vars = {
        "natural_frequency": _var(("modal_time", "mode"), analysis.frequency, "Hz",
                                  "natural frequency of the instantaneous structure"),
        "modal_mass": _var(("modal_time", "mode"), mass, "kg", "modal mass of the normalised "
                           "mode shape", description="phi' M_q phi"),
        "modal_stiffness": _var(("modal_time", "mode"), stiffness, "N/m",
                                "modal stiffness of the normalised mode shape",
                                description="omega^2 phi' M_q phi"),
        "platform_share": _var(("modal_time", "mode"), platform, "1",
                               "share of the mode's kinetic energy in the platform",
                               description="phi_p' M_0 phi_p / phi' M_q phi, M_0 = diag(m I, "
                               "R I_B R')"),
        "link_share": _var(("modal_time", "mode", "limb"), links, "1",
                           "share of the mode's kinetic energy in the link",
                           description="zeta_m' M_m zeta_m / phi' M_q phi"),
        "platform_translation_shape": _var(
            ("modal_time", "mode", "axis"), translation, "1",
            "mode shape: translation of the platform reference point B", normalisation=shape),
        "platform_rotation_shape": _var(
            ("modal_time", "mode", "axis"), rotation, "rad/m",
            "mode shape: small rotation of the platform", normalisation=shape),
        "link_deflection_shape": _var(
            ("modal_time", "mode", "limb", "station", "axis"), deflection, "1",
            "mode shape: displacement of the link's centre line", normalisation=shape),
        "platform_position": _var(("modal_time", "axis"), analysis.platform_position, "m",
                                  "nominal position of the platform reference point B"),
        "base_point": _var(("limb", "axis"), mech.base_points, "m",
                           "base joint centre A_m"),
        "cylinder_exit": _var(("modal_time", "limb", "axis"), centre_line[:, :, 0], "m",
                              "cylinder exit C_m, where the flexible link is clamped"),
        "joint_position": _var(("modal_time", "limb", "axis"), kin.joint_position, "m",
                               "spherical joint centre S_m on the platform"),
        "link_centre_line": _var(("modal_time", "limb", "station", "axis"), centre_line, "m",
                                 "undeformed centre line of the link at the stations"),
    }
    coords = {
        "modal_time": ("modal_time", analysis.time,
                       {"units": "s", "long_name": "time of the modal analysis"}),
        "mode": ("mode", np.arange(1, n_m + 1), {"long_name": "mode number"}),
        "limb": ("limb", list(mech.limb_names), {"long_name": "limb"}),
        "station": ("station", asm.link.station_fraction,
                    {"units": "1", "long_name": "position along the exposed link",
                     "description": "0 at the cylinder exit, 1 at the spherical joint"}),
        "axis": ("axis", ["x", "y", "z"], {"long_name": "fixed-frame axis"}),
    }
    attrs = {
        "title": f"elastokin mode shapes of case {case.name!r}",
        "case": case.name,
        "configuration": case.text,
        "elastokin_version": __version__,
        "conventions": CONVENTIONS,
        "normalisation": NORMALISATION,
        "element": case.discretization.element,
        "elements_per_link": case.discretization.elements_per_link,
        "n_dof": asm.n_dof,
        "link_radius_m": mech.section.radius,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def modes_dataset(case: Case, times, n_modes: int | None = None) -> xr.Dataset:
    """Frequencies, normalised mode shapes and geometry of ``case`` at ``times`` (s): the
    dataset of ``elastokin modes -o`` (``n_modes`` default ``case.modal.n_modes``)."""
    return to_modes_dataset(case, modal_analysis(case, times, n_modes or case.modal.n_modes))

