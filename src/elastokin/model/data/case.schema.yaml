$schema: "https://json-schema.org/draft/2020-12/schema"
title: elastokin case configuration
description: One kineto-elastodynamic case of a flexible 4-UPS-RPS robot. SI units throughout.
$defs:
  vector3:
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  positive: {type: number, exclusiveMinimum: 0}
  spring: {type: [number, "null"], exclusiveMinimum: 0}       # null: a rigid joint
  material:
    type: object
    additionalProperties: false
    required: [density, youngs_modulus, shear_modulus, poisson_ratio]
    properties:
      density: {$ref: "#/$defs/positive", description: "kg/m^3"}
      youngs_modulus: {$ref: "#/$defs/positive", description: "Pa"}
      shear_modulus: {$ref: "#/$defs/positive", description: "Pa"}
      poisson_ratio: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5}
      source: {type: string}
type: object
additionalProperties: false
required: [name, mechanism, section, materials, platform, gravity, trajectory, discretization,
           integration, damping, modal, stress]
properties:
  name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
  limits:
    type: object
    additionalProperties: false
    description: what one case may use before it is refused (estimated before any work)
    properties:
      max_memory_gib: {$ref: "#/$defs/positive", description: "GiB, default 6"}
      max_hours: {$ref: "#/$defs/positive", description: "hours, default 6"}
  mechanism:
    type: object
    additionalProperties: false
    required: [limbs, cylinder_length, link_length, min_length, max_length, max_condition_number,
               wrench_length_scale, plane_tolerance]
    properties:
      limbs:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [name, base_joint, base_point, platform_point]
          properties:
            name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
            base_joint: {enum: [revolute, universal]}
            revolute_axis: {$ref: "#/$defs/vector3"}
            base_point: {$ref: "#/$defs/vector3"}
            platform_point: {$ref: "#/$defs/vector3"}
      cylinder_length: {$ref: "#/$defs/positive"}
      link_length: {$ref: "#/$defs/positive"}
      min_length: {$ref: "#/$defs/positive"}
      max_length: {$ref: "#/$defs/positive"}
      max_condition_number: {type: number, minimum: 1}
      wrench_length_scale: {$ref: "#/$defs/positive"}
      plane_tolerance: {$ref: "#/$defs/positive"}
  section:
    type: object
    additionalProperties: false
    required: [radius]
    properties:
      radius: {$ref: "#/$defs/positive"}
  materials:
    type: object
    additionalProperties: false
    required: [links, platform]
    properties:
      links: {type: string}
      platform: {type: string}
      custom:
        type: object
        additionalProperties: {$ref: "#/$defs/material"}
  platform:
    type: object
    additionalProperties: false
    required: [mass, reference_material, inertia_per_mass]
    properties:
      mass: {$ref: "#/$defs/positive"}
      reference_material: {type: string}
      inertia_per_mass:
        type: array
        minItems: 3
        maxItems: 3
        items: {$ref: "#/$defs/vector3"}
  gravity: {$ref: "#/$defs/vector3"}
  trajectory:
    type: object
    additionalProperties: false
    required: [kind, duration]
    properties:
      kind: {enum: [circle, constant, quintic]}
      duration: {$ref: "#/$defs/positive"}
      circle:
        type: object
        additionalProperties: false
        required: [center, radius, angular_rate, orientation]
        properties:
          center: {$ref: "#/$defs/vector3"}
          radius: {type: number, minimum: 0}
          angular_rate: {type: number}
          phase: {type: number}
          orientation: {$ref: "#/$defs/vector3"}
      constant:
        type: object
        additionalProperties: false
        required: [position, orientation]
        properties:
          position: {$ref: "#/$defs/vector3"}
          orientation: {$ref: "#/$defs/vector3"}
      quintic:
        type: object
        additionalProperties: false
        required: [start_position, end_position, start_orientation, end_orientation]
        properties:
          start_position: {$ref: "#/$defs/vector3"}
          end_position: {$ref: "#/$defs/vector3"}
          start_orientation: {$ref: "#/$defs/vector3"}
          end_orientation: {$ref: "#/$defs/vector3"}
          move_duration: {$ref: "#/$defs/positive"}
  discretization:
    type: object
    additionalProperties: false
    required: [element, elements_per_link, stations_per_element]
    properties:
      element: {enum: [hermite5, hermite3]}
      elements_per_link: {type: integer, minimum: 1, maximum: 512}
      stations_per_element: {type: integer, minimum: 1, maximum: 64}
  integration:
    type: object
    additionalProperties: false
    required: [time_step, beta, gamma, initial_state]
    properties:
      time_step: {$ref: "#/$defs/positive"}
      beta: {$ref: "#/$defs/positive"}
      gamma: {type: number, minimum: 0.5}
      initial_state: {enum: [static, rest]}
  damping:
    type: object
    additionalProperties: false
    required: [ratios, frequencies]
    properties:
      ratios:
        type: array
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        minItems: 2
        maxItems: 2
      frequencies:
        oneOf:
          - {const: auto}
          - type: array
            items: {$ref: "#/$defs/positive"}
            minItems: 2
            maxItems: 2
  modal:
    type: object
    additionalProperties: false
    required: [n_modes, n_instants]
    properties:
      n_modes: {type: integer, minimum: 1}
      n_instants: {type: integer, minimum: 1}
  stress:
    type: object
    additionalProperties: false
    required: [formula]
    properties:
      formula: {enum: [exact, paper]}
  output:
    type: object
    additionalProperties: false
    description: what a case dataset keeps beyond its histories; an absent key keeps nothing more
    properties:
      centre_line_every:
        type: integer
        minimum: 0
        description: >
          keep the links' deflected centre lines (fixed frame) every this many steps and at
          the last step (0, the default: not kept)
      compression:
        enum: [none, zlib]
        description: >
          how the case file stores its arrays: none (the default; fastest to write and read) or
          zlib (deflate level 1 with shuffle; a third smaller, about five times slower to write)
  model:
    type: object
    additionalProperties: false
    description: model options beyond the paper; an absent key is the paper's model
    properties:
      geometric_stiffness:
        type: boolean
        description: stiffen each link by its axial force of the nominal loads (default false)
      shear_deformation:
        type: boolean
        description: Timoshenko links, shear strain and rotary inertia (hermite3; default false)
      shear_coefficient:
        description: shear coefficient of the section, dimensionless, or cowper (default)
        oneOf:
          - {const: cowper}
          - {type: number, exclusiveMinimum: 0, maximum: 2}
      joint_stiffness:
        type: object
        additionalProperties: false
        description: >
          springs in place of the rigid joints of each link; a key left out or null is a
          rigid joint (the default: every joint rigid)
        properties:
          clamp_translation:
            description: >
              translational spring at the cylinder exit, N/m: one stiffness, or axial (along
              the link) and lateral (across it); null is a rigid joint
            oneOf:
              - {$ref: "#/$defs/spring"}
              - type: object
                additionalProperties: false
                required: [axial, lateral]
                properties:
                  axial: {$ref: "#/$defs/positive"}
                  lateral: {$ref: "#/$defs/positive"}
          clamp_rotation:
            $ref: "#/$defs/spring"
            description: rotational spring (twist and bending) at the cylinder exit, N m/rad; null is a rigid joint
          spherical_translation:
            $ref: "#/$defs/spring"
            description: translational spring at the spherical joint, N/m; null is a rigid joint
