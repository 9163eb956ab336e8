# The reference case of the 4-UPS-RPS study: geometry G1 of docs/reference-geometry.md, the paper's circle
# (17), steel links of radius 20 mm, an aluminium platform of 36.28 kg. SI units throughout
# (m, kg, s, rad, Pa, Hz). Every key is explained in config/README.md.
name: reference

mechanism:
  # Limb 1 is R-P-S: its spherical joint S_1 stays in the plane through A_1 normal to the revolute
  # axis. Limbs 2-5 are U-P-S. base_point: A_m in the fixed frame (m); platform_point: b_m in the
  # platform frame, from the platform's reference point B (m). G1: base joints on a circle of
  # radius 0.50 at 0, 72, 144, -144, -72 deg; platform joints on a circle of radius 0.30 twisted by
  # 0, +30, -15, +15, -30 deg.
  limbs:
    - name: "1"
      base_joint: revolute
      revolute_axis: [0.0, 0.0, 1.0]
      base_point: [0.0, -0.5, 0.0]
      platform_point: [-0.3, 0.0, 0.0]
    - name: "2"
      base_joint: universal
      base_point: [0.0, -0.1545084972, -0.4755282581]
      platform_point: [0.0623735072, 0.0, -0.2934442802]
    - name: "3"
      base_joint: universal
      base_point: [0.0, 0.4045084972, -0.2938926261]
      platform_point: [0.1887961173, 0.0, -0.2331437884]
    - name: "4"
      base_joint: universal
      base_point: [0.0, 0.4045084972, 0.2938926261]
      platform_point: [0.1887961173, 0.0, 0.2331437884]
    - name: "5"
      base_joint: universal
      base_point: [0.0, -0.1545084972, 0.4755282581]
      platform_point: [0.0623735072, 0.0, 0.2934442802]
  cylinder_length: 0.670    # l_o: rigid oscillating rod, base joint to cylinder exit, m
  link_length: 0.841        # l_e: flexible expansion link (piston rod), m
  min_length: 0.861         # shortest admissible limb length A_m-S_m, m
  max_length: 1.451         # longest admissible limb length, m
  max_condition_number: 100.0   # refuse poses whose 6x6 wrench matrix is worse conditioned
  wrench_length_scale: 0.25     # m; the wrench matrix's moment columns are divided by it, so its
                                # condition number weighs forces and moments alike (6.0-6.4 here)
  plane_tolerance: 1.0e-6   # largest admissible distance of S_1 from its revolute plane, m

section:
  radius: 0.020             # solid circular link section, m (the paper's literal 2 mm: 0.002)

materials:
  links: steel              # steel | aluminium | copper | a name defined under `custom`
  platform: aluminium
  custom: {}                # name: {density, youngs_modulus, shear_modulus, poisson_ratio, source}

platform:
  # Rigid platform; B is its centre of mass. `mass` is its mass when made of `reference_material`;
  # another material scales it by the density ratio (same geometry).
  mass: 36.28               # kg
  reference_material: aluminium
  # Inertia tensor about B divided by the mass, in the platform frame, m^2 (a disc of radius
  # 0.35 m: 2.222 kg m^2 about its normal, the platform-frame y axis, 1.115 kg m^2 in-plane).
  inertia_per_mass:
    - [0.030733, 0.0, 0.0]
    - [0.0, 0.061246, 0.0]
    - [0.0, 0.0, 0.030733]

gravity: [0.0, 0.0, -9.80665]   # m/s^2, fixed frame

trajectory:
  kind: circle              # circle | constant | quintic
  duration: 1.0             # s
  circle:                   # paper (17): x = cx + r cos(w t + phase), y = cy + r sin(w t + phase)
    center: [0.92, -0.15, 0.0]
    radius: 0.03
    angular_rate: 2.0       # w, rad/s
    phase: 0.0              # rad
    orientation: [0.0, 0.0, 1.5707963267948966]   # (alpha, beta, gamma), R = Rz Ry Rx, rad

discretization:
  element: hermite5         # hermite5 (18-DOF, with curvature DOF) | hermite3 (12-DOF)
  # 4 elements: the mesh study (results/validation/mesh_convergence.nc) puts the first natural
  # frequency at ~1e-12 of its converged value (observed order 8), the peak stress within 5e-6
  # of 32 elements (order 1, the axial strain of the linear u field) and the platform
  # displacement exact on every mesh; hermite3 would need 32 elements for 1e-6 in f1.
  elements_per_link: 4
  stations_per_element: 2   # stress stations: element ends and (k - 1) interior points

integration:
  # 0.2 ms: at least 40 steps per period of the first mode along the path (f1 <= 115 Hz), so
  # average acceleration's period error (w dt)^2/12 stays below 0.2 %; halving it changes the
  # displacement-error history by ~1e-6 of its peak and the peaks (quasi-static) not at all
  # (results/validation/time_step_convergence.nc).
  time_step: 2.0e-4         # s
  beta: 0.25                # Newmark beta (average acceleration)
  gamma: 0.5                # Newmark gamma
  initial_state: static     # static (quasi-static solution at t = 0) | rest (zero elastic state)

damping:
  ratios: [0.02, 0.02]      # Rayleigh damping ratios at the two frequencies below
  frequencies: auto         # auto (first two natural frequencies at t = 0) | [f1, f2] in Hz

modal:
  n_modes: 10               # lowest natural frequencies reported
  n_instants: 51            # instants, evenly spaced over the trajectory

stress:
  formula: exact            # exact (solid circle) | paper (eqs. 14-15 as printed)
