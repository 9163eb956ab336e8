"""The case dataset: a simulated case's results with names, units and attributes.

One case → one :class:`xarray.Dataset`. Every variable has ``units`` (udunits) and ``long_name``;
each platform error is a translation (``displacement_error``, ``velocity_error``,
``acceleration_error``, in m, m/s, m/s^2) and a rotation (:data:`elastokin.quantities.ROTATION`:
``rotation_error``, ``angular_velocity_error``, ``angular_acceleration_error``, in rad, rad/s,
rad/s^2), each along the fixed-frame ``axis`` x, y, z. The global attributes are CF's
(:func:`elastokin.io.netcdf.global_attributes`) and hold the full configuration (YAML), the
package version and the conventions, so each file can be traced to what produced it.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .._version import __version__
from ..io.netcdf import global_attributes
from ..model.config import Case
from ..quantities import AXES, COMPONENT_UNITS, ROTATION
from .case import CaseResult

CONVENTIONS = (
    "Fixed frame O-XYZ at the base centre, +X towards the platform. Platform orientation "
    "R = Rz(gamma) Ry(beta) Rx(alpha) (fixed axes X, Y, Z). Platform errors h_0 = (dx, dy, dz, "
    "rx, ry, rz): small displacement of the platform reference point B and small rotation "
    "vector, both in the fixed frame, elastic part only (actual minus nominal motion). Link "
    "local frame: x along the limb from the base joint A_m to the spherical joint S_m, "
    "y = normalize(Z x e), z = x cross y. Stations: fraction of the exposed link from the "
    "cylinder exit (0) to the spherical joint (1). KED: elastic-rigid coupling neglected."
)


def _var(dims, data, units, long_name, **attrs):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name, **attrs})


def to_dataset(case: Case, result: CaseResult) -> xr.Dataset:
    """The self-describing dataset of one simulated case."""
    mech = case.mechanism
    data_vars = {}
    for quantity, values in (("displacement", result.displacement_error),
                             ("velocity", result.velocity_error),
                             ("acceleration", result.acceleration_error)):
        lin, ang = COMPONENT_UNITS[quantity]
        name = f"{quantity}_error"
        data_vars[name] = _var(
            ("time", "axis"), values[:, :3], lin, f"platform {quantity} error",
            description=f"elastic {quantity} of the platform reference point B, fixed frame")
        data_vars[ROTATION[name]] = _var(
            ("time", "axis"), values[:, 3:], ang, f"platform {ROTATION[name].replace('_', ' ')}",
            description=f"elastic {ROTATION[name][:-6].replace('_', ' ')} of the platform "
            "(small rotation vector), about the fixed-frame axes")
        data_vars[f"{name}_magnitude"] = _var(
            ("time",), np.linalg.norm(values[:, :3], axis=1), lin,
            f"platform translational {quantity} error magnitude")
    peak = result.equivalent_stress.max(axis=2)
    data_vars.update(
        platform_position=_var(("time", "axis"), result.platform_position, "m",
                               "nominal position of the platform reference point B"),
        limb_length=_var(("time", "limb"), result.limb_length, "m",
                         "limb length from base joint A_m to spherical joint S_m"),
        exposed_length=_var(("time", "limb"), result.exposed_length, "m",
                            "exposed (flexible) length of the expansion link"),
        condition_number=_var(("time",), result.condition_number, "1",
                              "condition number of the 6x6 wrench matrix"),
        actuator_force=_var(("time", "limb"), result.actuator_force, "N",
                            "rigid-body actuator force along the limb",
                            description="inverse dynamics of the rigid platform on two-force "
                            "limbs and the R-P-S constraint (platform weight and "
                            "inertia; link masses neglected), tension positive"),
        equivalent_stress=_var(("time", "limb", "station"), result.equivalent_stress, "Pa",
                               "von Mises equivalent stress in the link",
                               formula=case.stress_formula),
        max_equivalent_stress=_var(("time", "limb"), peak, "Pa",
                                   "maximum equivalent stress along the link"),
        peak_equivalent_stress=_var(("limb",), peak.max(axis=0), "Pa",
                                    "maximum equivalent stress along the link over time"),
        buckling_ratio=_var(("time", "limb"), result.buckling_ratio, "1",
                            "largest axial compression over the Euler buckling load",
                            description="clamped at the cylinder exit, pinned at the spherical "
                            "joint: P_cr = 20.19 E I / L^2"),
        natural_frequency=_var(("modal_time", "mode"), result.natural_frequency, "Hz",
                               "natural frequency of the instantaneous structure"),
    )
    bal = result.balance
    data_vars.update(
        kinetic_energy=_var(("time",), bal.kinetic, "J", "elastic kinetic energy 1/2 v'Mv"),
        strain_energy=_var(("time",), bal.strain, "J", "strain energy 1/2 u'Ku"),
        external_work=_var(("time",), bal.external_work, "J",
                           "cumulative work of the generalized loads Q"),
        dissipated_energy=_var(("time",), bal.dissipated, "J",
                               "cumulative energy dissipated by the Rayleigh damping"),
        parametric_work=_var(("time",), bal.parametric_work, "J",
                             "cumulative work of the change of M and K along the path"),
        energy_residual=_var(("time",), bal.residual, "J",
                             "energy balance residual: change of energy minus the works",
                             description="E(t) - E(0) - (W_ext - W_diss + W_par)"),
        equation_residual=_var(("time",), bal.equation_residual, "1",
                               "relative residual of the equations of motion",
                               description="|M a + C v + K u - Q| over the largest term norm"),
    )
    energy_scale = np.abs(np.concatenate([bal.kinetic + bal.strain, bal.external_work,
                                          bal.dissipated, bal.parametric_work])).max()
    coords = {
        "time": ("time", result.time, {"units": "s", "long_name": "time",
                                       "standard_name": "time"}),
        "axis": ("axis", list(AXES), {"long_name": "fixed-frame axis"}),
        "limb": ("limb", list(mech.limb_names), {"long_name": "limb"}),
        "station": ("station", result.station_fraction,
                    {"units": "1", "long_name": "position along the exposed link",
                     "description": "0 at the cylinder exit, 1 at the spherical joint"}),
        "mode": ("mode", np.arange(1, result.natural_frequency.shape[1] + 1),
                 {"units": "1", "long_name": "mode number"}),
        "modal_time": ("modal_time", result.modal_time,
                       {"units": "s", "long_name": "time of the modal analysis",
                        "standard_name": "time"}),
    }
    if result.constraint_force.shape[1]:
        names = [mech.limbs[k].name for k in mech.revolute_limbs]
        coords["revolute_limb"] = ("revolute_limb", names, {"long_name": "R-P-S limb"})
        data_vars["constraint_force"] = _var(
            ("time", "revolute_limb"), result.constraint_force, "N",
            "rigid-body constraint force along the revolute axis at the spherical joint")
    if result.centre_lines is not None:
        lines = result.centre_lines
        coords["centre_line_time"] = ("centre_line_time", result.time[lines["step"]], {
            "units": "s", "long_name": "time of a kept centre line", "standard_name": "time"})
        line_dims = ("centre_line_time", "limb", "station", "axis")
        data_vars.update(
            base_point=_var(("limb", "axis"), mech.base_points, "m", "base joint centre A_m"),
            cylinder_exit=_var(("centre_line_time", "limb", "axis"), lines["cylinder_exit"],
                               "m", "cylinder exit C_m, where the flexible link is clamped"),
            link_centre_line=_var(line_dims, lines["centre_line"], "m",
                                  "undeformed centre line of the link at the stations"),
            link_deflection=_var(line_dims, lines["deflection"], "m",
                                 "elastic displacement of the link's centre line",
                                 description="fixed frame, at the stations"))
    a, b = result.rayleigh
    attrs = {
        **global_attributes(f"elastokin KED case {case.name!r}",
                            f"case {case.name!r} simulated"),
        "case": case.name,
        "configuration": case.text,
        "elastokin_version": __version__,
        "conventions": CONVENTIONS,
        "element": case.discretization.element,
        "elements_per_link": case.discretization.elements_per_link,
        "n_dof": result.n_dof,
        "newmark_beta": case.integration.beta,
        "rayleigh_mass_coefficient": a,
        "rayleigh_stiffness_coefficient": b,
        "damping_frequencies_hz": np.asarray(result.damping_frequencies),
        "link_material": mech.link_material.name,
        "platform_material": mech.platform.material.name,
        "platform_mass_kg": mech.platform.mass,
        "link_radius_m": mech.section.radius,
        "relative_energy_residual": float(np.abs(bal.residual).max() / energy_scale),
        "max_equation_residual": float(bal.equation_residual.max()),
        "model_warnings": "; ".join(result.warnings) or "none",
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)
