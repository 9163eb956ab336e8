# The parametric study of the 4-UPS-RPS robot (the paper's sweeps; the sweep values are those of
# docs/reference-geometry.md §7). `snakemake --cores 2` runs it; config/README.md explains every key, and
# src/elastokin/study/data/study.schema.yaml validates this file before any job runs.
#
# A case is the base case with some of its keys changed. Each case is named from what it changes
# (platform.mass=26.28 -> platform_mass-26.28, a case equal to the base case -> base) and computed
# once, however many sweeps contain it: results/cases/<case>.nc. Each sweep concatenates its cases
# along its parameters: results/sweeps/<sweep>.nc.

# The base case: a case configuration file (relative to this file), then dotted case keys that
# change it for the whole study (values are read like `elastokin run --set key=value`).
base_case: reference.yaml
overrides: {}
  # integration.time_step: 1.0e-4         # s, e.g. a finer step for every case

sweeps:
  # A sweep varies case keys (dotted, as in the case file):
  #   parameters: {key: values, ...}  the keys vary together (lists of equal length), one dimension
  #   product:    {key: values, ...}  every combination, one dimension per key
  # A value list may be given as a mapping {values, name, units, long_name}: `name` is the
  # dimension in the sweep dataset (default: the key with '_' for '.'), `units` and `long_name`
  # label it. No parameters: the base case alone, along its trajectory.
  # `figures`: what to draw from the sweep, each {kind, number, ...}: kind errors_time, stress_time,
  # frequencies_time (along the path) or errors, stress, frequency (vs a parameter); number: the
  # source paper's figure number (it starts the file name); axis: {parameter, name, long_name,
  # units, scale} of a trend figure's horizontal axis (displayed = scale x value).

  pose:
    description: the reference case along the circle of paper (17), pose dependence
    parameters: {}
    figures:
      - {kind: errors_time, number: 2}
      - {kind: stress_time, number: 6}
      - {kind: frequencies_time, number: 10}

  platform_mass:
    description: platform mass at fixed (aluminium) material; inertia in proportion
    parameters:
      platform.mass:
        values: [26.28, 31.28, 36.28, 41.28, 46.28]   # kg
        units: kg
        long_name: platform mass
    figures:
      - {kind: errors, number: 3}
      - {kind: stress, number: 7}
      - {kind: frequency, number: 11}

  link_radius:
    description: radius of the links' solid circular section
    parameters:
      section.radius:
        values: [0.016, 0.018, 0.020, 0.022, 0.024]   # m
        name: link_radius
        units: m
        long_name: link radius
    figures:
      - {kind: errors, number: 4, axis: {units: mm, scale: 1000}}
      - kind: stress
        number: 8
        axis: {name: link_diameter, long_name: link diameter, units: mm, scale: 2000}
      - {kind: frequency, number: 13, axis: {units: mm, scale: 1000}}

  materials:
    description: materials of the platform (its mass scales with the density) and of the links
    product:
      materials.platform:
        values: [steel, aluminium, copper]
        name: platform_material
        long_name: platform material
      materials.links:
        values: [steel, aluminium, copper]
        name: link_material
        long_name: link material
    figures:
      - {kind: errors, number: 5}
      - {kind: stress, number: 9}
      - {kind: frequency, number: 12}

# Global sensitivity (Sobol indices, SALib): uniform ranges around the reference case; Saltelli's
# sample is base_samples x (parameters + 2) cases (here 16 x 8 = 128), which store their
# indicators only. The links' Young's modulus and density are varied on a copy of the paper's
# steel (its G stays 70 GPa); the damping ratio sets both Rayleigh ratios. N = 16 shows the
# ranking, not converged indices (intervals about +-0.4): raise base_samples (a power of 2) for
# tighter ones, they shrink as 1/sqrt(N). Measured: the link radius's total index settles from
# N = 64 (512 cases); at N = 128 (1,024 cases, 6 min on 2 cores) it is 0.78-0.89 +- 0.16.
sensitivity:
  base_samples: 16
  overrides:
    materials.custom.sampled_steel: {density: 7850, youngs_modulus: 2.06e+11, shear_modulus: 7.0e+10, poisson_ratio: 0.28, source: "the paper's steel, sampled"}
    materials.links: sampled_steel
  parameters:
    platform.mass: {range: [30.0, 42.5], units: kg, long_name: platform mass}
    section.radius: {range: [0.016, 0.024], units: m, long_name: link radius}
    materials.custom.sampled_steel.youngs_modulus: {range: [1.9e+11, 2.2e+11], name: link_youngs_modulus, units: Pa, long_name: link Young's modulus}
    materials.custom.sampled_steel.density: {range: [7600.0, 8100.0], name: link_density, units: kg/m^3, long_name: link density}
    damping.ratios.0: {range: [0.01, 0.05], name: damping_ratio, also: [damping.ratios.1], units: "1", long_name: Rayleigh damping ratio}
    mechanism.cylinder_length: {range: [0.64, 0.70], units: m, long_name: cylinder length}
  outputs: [peak_displacement_error, peak_stress, lowest_first_frequency, mean_first_frequency]

# A map of the structure at rest over the platform positions around the path (B's height from
# the R-P-S constraint, the base case's orientation): 41 x 41 poses.
workspace_map:
  x: {range: [0.80, 1.10], n: 41}      # m
  y: {range: [-0.30, 0.00], n: 41}     # m
  n_modes: 3

# Design optimisation (pymoo): the links' radius and material that trade link mass against the
# platform's peak displacement error along the path (NSGA-II survival), with the peak stress
# below the material's allowable stress over a safety factor and the lowest first natural
# frequency above a limit. Every design is a case of the whole path (population x generations
# designs at most); the knee of the front is computed as a full case. The allowable stresses
# are assumed yield strengths, not the paper's (it gives none): S235 structural steel, 6061-T6
# aluminium, annealed copper.
optimisation:
  variables:
    section.radius: {range: [0.008, 0.030], name: link_radius, units: m, long_name: link radius}
    materials.links: {choices: [steel, aluminium, copper], name: link_material, long_name: link material}
  objectives: [link_mass, peak_displacement_error]
  constraints:
    allowable_stress: {steel: 2.35e+8, aluminium: 2.76e+8, copper: 7.0e+7}   # Pa
    safety_factor: 2.0
    min_first_frequency: 40.0   # Hz
  population: 12
  generations: 6

# Readings of the paper: its claims tested again on other defensible versions of the study.
# Each reading changes the base case (`overrides`) and may replace some sweeps' parameters
# (`sweeps`); its sweeps are computed as sweeps of their own (results/sweeps/<reading>--<sweep>.nc),
# sharing every case they have in common with the others. With time_step_check (the default)
# every sweep of a reading is also computed at half its time step, and an acceleration claim
# gets a verdict only where the two agree. as_configured is the study's own sweeps.
readings:
  as_configured:
    description: the study's sweeps; the platform keeps its geometry, so its mass follows its density (36.3, 105.5, 120.4 kg for aluminium, steel, copper)
  platform_mass_fixed:
    description: the platform keeps 36.28 kg whatever its material, so materials act through the links only
    sweeps:
      materials:
        product:
          materials.platform: {values: [steel, aluminium, copper], name: platform_material, also: [platform.reference_material]}
          materials.links: {values: [steel, aluminium, copper], name: link_material}
  same_material:
    description: platform and links of one material (the materials sweep along its diagonal)
    sweeps:
      materials:
        parameters:
          materials.platform: {values: [steel, aluminium, copper], name: platform_material}
          materials.links: {values: [steel, aluminium, copper], name: link_material}
  from_rest:
    description: the elastic state starts from rest instead of the static deflection under gravity
    overrides: {integration.initial_state: rest}
  literal_2mm_links:
    description: the paper's literal 2 mm link radius (the study reads it as 20 mm); far outside a linear model's range (sag of tenths of a metre), shown for completeness. Its equation residuals (3e-9 to 2e-7) are round-off of the Newmark solve amplified by 1/(beta dt^2 omega_1^2) ~ 1e7 with f1 below 1 Hz, within their tolerance (validation chapter), and their energy balance holds to 2e-6
    overrides: {section.radius: 0.002}
    sweeps:
      link_radius:
        parameters:
          section.radius: {values: [0.0016, 0.0018, 0.0020, 0.0022, 0.0024], name: link_radius, units: m, long_name: link radius}
  faster_path:
    description: the circle ten times faster (the same 2 rad of it in 0.1 s)
    overrides: {trajectory.circle.angular_rate: 20.0, trajectory.duration: 0.1}

# Thresholds of the tests of the paper's claims (fractions; the report states them).
claims:
  flat_tolerance: 0.01      # a trend is flat when its fitted change over the sweep < 1 % of the mean
  stress_reference: 6.0e+6  # Pa, the paper's maximum equivalent stress on limb 1 (claim 4)
  stress_tolerance: 0.25    # claim 4 holds within +-25 % of stress_reference
  little_influence: 0.10    # "little influence" (claim 7): spread (max - min) / mean < 10 %
  pose_variation: 0.01      # "varies with the pose" (claim 8): range / mean along the path > 1 %
  little_influence_relative: 0.25   # claim 7: the materials' spread < 25 % of the radius sweep's
  tie_tolerance: 1.0e-6     # argmax / argmin: cases within 1e-6 (relative) of the extreme are tied

report:
  title: Kineto-elastodynamic study of the 4-UPS-RPS parallel robot
  # The report's validation chapter (results/validation/): the base case against OpenSeesPy at
  # fixed poses, its mesh and time-step convergence, the energy balance of every case. The sizes:
  validation:
    element_counts: [1, 2, 4, 8, 16, 32, 64]   # elements per link of the mesh study (64: 2871 DOF)
    time_steps: [2.0e-3, 1.0e-3, 5.0e-4, 2.5e-4, 1.25e-4]   # s, the time-step study (whole path)
    opensees:
      poses: [home, quarter, half, three_quarter, general]   # circle at wt = 0, pi/2, pi, 3pi/2; off it
      radii: [0.002, 0.020]                    # m, link radii of the cross-check
