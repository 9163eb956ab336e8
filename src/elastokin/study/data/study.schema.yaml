$schema: "https://json-schema.org/draft/2020-12/schema"
title: elastokin study configuration
description: >
  A parametric study of the 4-UPS-RPS robot: a base case and sweeps of its keys
  (config/config.yaml, explained in config/README.md). Validated before any job runs; the
  cases of the sweeps are then validated against the case schema of the elastokin package.
$defs:
  grid_axis:
    type: object
    additionalProperties: false
    required: [range]
    properties:
      range: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
      n: {type: integer, minimum: 2, default: 21}
  value:
    description: a swept value (a number, or a name that becomes part of a file name)
    oneOf:
      - type: number
      - type: boolean
      - type: string
        pattern: "^[A-Za-z0-9_.+-]+$"
  values:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/value"}
  parameter:
    description: the values of one dotted case key, as a list or with labels
    oneOf:
      - $ref: "#/$defs/values"
      - type: object
        additionalProperties: false
        required: [values]
        properties:
          values: {$ref: "#/$defs/values"}
          name:
            description: dimension name in the sweep dataset (default the key, '.' -> '_')
            type: string
            pattern: "^[A-Za-z_][A-Za-z0-9_]*$"
          units: {type: string, description: "units of the values, e.g. kg, m"}
          long_name: {type: string, description: "axis label, e.g. platform mass"}
          also:
            type: array
            description: more dotted keys that take the same values (no dimension of their own)
            items: {type: string}
  parameters:
    type: object
    propertyNames: {pattern: "^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z0-9_]+)*$"}
    additionalProperties: {$ref: "#/$defs/parameter"}
  figure:
    type: object
    additionalProperties: false
    required: [kind]
    properties:
      kind:
        enum: [errors_time, stress_time, frequencies_time, errors, stress, frequency]
      number: {type: integer, minimum: 1, description: "the source paper's figure number"}
      name: {type: string, pattern: "^[A-Za-z0-9_.+-]+$", description: "file stem"}
      caption: {type: string}
      axis:
        type: object
        additionalProperties: false
        properties:
          parameter: {type: string, description: "the sweep dimension on the horizontal axis"}
          name: {type: string, pattern: "^[A-Za-z0-9_.+-]+$"}
          long_name: {type: string}
          units: {type: string}
          scale: {type: number, exclusiveMinimum: 0}
  sweep:
    type: object
    additionalProperties: false
    properties:
      description: {type: string}
      parameters: {$ref: "#/$defs/parameters"}
      product: {$ref: "#/$defs/parameters"}
      figures:
        type: array
        items: {$ref: "#/$defs/figure"}
    not: {required: [parameters, product]}
type: object
additionalProperties: false
required: [base_case, sweeps]
properties:
  base_case:
    type: string
    description: case configuration file, relative to the study configuration file
  overrides:
    type: object
    description: dotted case keys changed for the whole study
    default: {}
  sweeps:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
    additionalProperties: {$ref: "#/$defs/sweep"}
  execution:
    type: object
    additionalProperties: false
    default: {}
    description: how the cases run and what they store
    properties:
      chunk_size:
        description: >
          cases computed by one job (one process: imports and compiled kernels loaded once);
          the cases of each sweep are cut into chunks of this size in the sweep's order.
          auto: max(16, ceil(2 sqrt(n))) for a study of n cases, in an even number of chunks
        oneOf:
          - {type: integer, minimum: 1}
          - {const: auto}
        default: auto
      store:
        description: >
          what a case dataset keeps: full histories, or its trend indicators only (for large
          studies; the base case always keeps its histories)
        enum: [full, indicators]
        default: full
      sweep_histories_max_cases:
        description: >
          a sweep dataset keeps its cases' histories along the path up to this many cases;
          a larger sweep keeps their indicators and first frequencies along the path only
          (its case datasets still keep their histories, as store says). The paper's figures
          draw histories of sweeps of at most 9 cases
        type: integer
        minimum: 0
        default: 25
  sensitivity:
    type: object
    additionalProperties: false
    description: >
      a global sensitivity study (Sobol indices): uniform ranges of case keys, Saltelli's sample
      of base_samples × (parameters + 2) cases, their indicators as outputs
    required: [parameters]
    properties:
      parameters:
        type: object
        minProperties: 2
        additionalProperties:
          type: object
          additionalProperties: false
          required: [range]
          properties:
            range: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
            name: {type: string, pattern: "^[A-Za-z_][A-Za-z0-9_]*$"}
            units: {type: string}
            long_name: {type: string}
            also:
              type: array
              description: more dotted keys that take the same value
              items: {type: string}
      base_samples: {type: integer, minimum: 8, default: 64}
      outputs:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [peak_displacement_error, peak_stress, lowest_first_frequency,
                       mean_first_frequency]}
      seed: {type: integer, default: 1}
      resamples: {type: integer, minimum: 10, default: 200}
      overrides:
        type: object
        description: dotted case keys changed for the cases of the sample only
  readings:
    type: object
    description: >
      readings of the paper: the claims tested again on the base case changed by `overrides`
      and with some sweeps' parameters replaced; as_configured is the study's own sweeps
    propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        description: {type: string}
        overrides: {type: object, description: dotted case keys changed for the reading}
        sweeps:
          type: object
          description: sweeps of the study whose parameters the reading replaces
          additionalProperties:
            type: object
            additionalProperties: false
            properties:
              parameters: {$ref: "#/$defs/parameters"}
              product: {$ref: "#/$defs/parameters"}
            not: {required: [parameters, product]}
        time_step_check:
          type: boolean
          default: true
          description: every sweep of the reading also at half the time step
  optimisation:
    type: object
    additionalProperties: false
    description: >
      a design optimisation (pymoo): design variables among case keys, one or two objectives,
      constraints along the trajectory; every design is a case of the whole path
    required: [variables, constraints]
    properties:
      variables:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            range: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
            choices: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
            name: {type: string, pattern: "^[A-Za-z_][A-Za-z0-9_]*$"}
            units: {type: string}
            long_name: {type: string}
          oneOf:
            - required: [range]
            - required: [choices]
      objectives:
        type: array
        minItems: 1
        maxItems: 2
        uniqueItems: true
        items: {enum: [link_mass, peak_displacement_error]}
      constraints:
        type: object
        additionalProperties: false
        required: [allowable_stress]
        properties:
          allowable_stress:
            type: object
            description: allowable stress of each link material, Pa
            additionalProperties: {type: number, exclusiveMinimum: 0}
          safety_factor: {type: number, minimum: 1, default: 1}
          min_first_frequency: {type: number, minimum: 0, default: 0}
      population: {type: integer, minimum: 4, default: 16}
      generations: {type: integer, minimum: 1, default: 8}
      seed: {type: integer, default: 1}
      overrides:
        type: object
        description: dotted case keys changed for every design
  workspace_map:
    type: object
    additionalProperties: false
    description: >
      a map of the structure over a grid of platform positions (x, y of B, m; its height from
      the R-P-S constraint), at the base case's orientation, without time integration
    required: [x, y]
    properties:
      x: {$ref: "#/$defs/grid_axis"}
      y: {$ref: "#/$defs/grid_axis"}
      n_modes: {type: integer, minimum: 1, default: 3}
      orientation:
        type: array
        description: the platform's angles (alpha, beta, gamma), rad, R = Rz Ry Rx; default the base case's
        minItems: 3
        maxItems: 3
        items: {type: number}
  study:
    type: string
    description: >
      a study configuration file that replaces this one (given on the command line,
      --config study=FILE); the same on the cluster as locally
  claims:
    type: object
    additionalProperties: false
    default: {}
    properties:
      flat_tolerance: {type: number, exclusiveMinimum: 0, default: 0.01}
      stress_reference: {type: number, exclusiveMinimum: 0, default: 6.0e+6}
      stress_tolerance: {type: number, exclusiveMinimum: 0, default: 0.25}
      little_influence: {type: number, exclusiveMinimum: 0, default: 0.10}
      pose_variation: {type: number, exclusiveMinimum: 0, default: 0.01}
      little_influence_relative: {type: number, exclusiveMinimum: 0, default: 0.25}
      tie_tolerance: {type: number, minimum: 0, default: 1.0e-6}
  report:
    type: object
    additionalProperties: false
    default: {}
    properties:
      title:
        type: string
        default: Kineto-elastodynamic study of the 4-UPS-RPS parallel robot
      chapters:
        description: >
          the report's chapters that do not depend on the study's cases, each run once a study
          whatever its size (about 30 s on two cores): the validation chapter (the OpenSees
          cross-check, the convergence studies, the energy balances of the cases), the base
          case's mode shapes and the model-variant table. A study leaves one out by not naming
          it; its report then says so. Default: all three
        type: array
        uniqueItems: true
        items: {enum: [validation, modes, model_variants]}
        default: [validation, modes, model_variants]
      validation:
        type: object
        additionalProperties: false
        description: >
          sizes of the studies of the report's validation chapter (results/validation/,
          validation/crosscheck.py); a missing key takes the default of
          validation.crosscheck.DEFAULTS, stated here
        properties:
          element_counts:
            description: "elements per link of the mesh study (default [1, 2, 4, 8, 16, 32, 64])"
            type: array
            minItems: 3
            uniqueItems: true
            items: {type: integer, minimum: 1}
          time_steps:
            description: "time steps of the time-step study, s (default [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4])"
            type: array
            minItems: 3
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
          opensees:
            type: object
            additionalProperties: false
            properties:
              poses:
                description: "poses of the OpenSees cross-check (default all five)"
                type: array
                minItems: 1
                uniqueItems: true
                items: {enum: [home, quarter, half, three_quarter, general]}
              radii:
                description: "link radii of the OpenSees cross-check, m (default [0.002, 0.020])"
                type: array
                minItems: 1
                uniqueItems: true
                items: {type: number, exclusiveMinimum: 0}
