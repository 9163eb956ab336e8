# A tiny study for the end-to-end test (tests/test_workflow.py): three cases on a coarse mesh and
# a short trajectory, one figure of each kind, and a small validation chapter. Run it in a
# scratch directory instead of config/config.yaml (the same command works on a cluster):
#   snakemake -d SCRATCH --config study=$PWD/config/tiny.yaml --cores 2
base_case: reference.yaml
overrides:
  integration.time_step: 1.0e-3      # s
  trajectory.duration: 0.1           # s
  modal.n_instants: 3
  modal.n_modes: 4
  discretization.elements_per_link: 2

sweeps:
  pose:
    description: the base case along its (short) trajectory
    parameters: {}
    figures:
      - {kind: errors_time, number: 2}
      - {kind: frequencies_time, number: 10}
  platform_mass:
    description: two platform masses
    parameters:
      platform.mass: {values: [26.28, 36.28], units: kg, long_name: platform mass}
    figures:
      - {kind: errors, number: 3}
      - {kind: frequency, number: 11}
  link_material:
    description: two link materials
    parameters:
      materials.links: {values: [steel, aluminium], name: link_material, long_name: link material}
    figures:
      - {kind: stress, number: 9}

sensitivity:
  base_samples: 8                  # 8 x (2 + 2) = 32 cases of the short path
  parameters:
    platform.mass: {range: [30.0, 42.5], units: kg, long_name: platform mass}
    section.radius: {range: [0.016, 0.024], units: m, long_name: link radius}
  outputs: [peak_displacement_error, lowest_first_frequency]
  resamples: 50

workspace_map:
  x: {range: [0.88, 0.96], n: 3}
  y: {range: [-0.19, -0.11], n: 3}
  n_modes: 2

report:
  validation:
    element_counts: [1, 2, 4, 8]
    time_steps: [2.0e-3, 1.0e-3, 5.0e-4, 2.5e-4]   # s
    opensees: {poses: [home], radii: [0.020]}
