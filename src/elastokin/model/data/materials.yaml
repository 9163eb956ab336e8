# Built-in materials of elastokin. SI units: density kg/m^3, moduli Pa.
#
# aluminium and steel: the source paper's Tables 1 and 2 (Chen, Liang, Deng, Wang, "Elastokinetics
# modeling and characteristic analysis of the parallel robot mechanism", Journal of
# Vibroengineering, article 1822), kept as printed. The printed steel shear modulus (70 GPa)
# disagrees with E / 2(1 + nu) = 80.5 GPa; it is the paper's data, so it is kept here, and a user
# who wants the consistent value defines a material of their own.
# copper: the paper uses copper without giving its data; these are handbook values for annealed
# pure copper (ASM Handbook Vol. 2, Properties of Pure Metals: E = 115-130 GPa, nu = 0.34,
# rho = 8.96 g/cm^3), with G = 44 GPa as listed for C10100 copper.
aluminium:
  density: 2700.0
  youngs_modulus: 72.0e+9
  shear_modulus: 26.0e+9
  poisson_ratio: 0.32
  source: "source paper, Table 1"
steel:
  density: 7850.0
  youngs_modulus: 206.0e+9
  shear_modulus: 70.0e+9
  poisson_ratio: 0.28
  source: "source paper, Table 2 (printed G kept; E/2(1+nu) would be 80.5 GPa)"
copper:
  density: 8960.0
  youngs_modulus: 117.0e+9
  shear_modulus: 44.0e+9
  poisson_ratio: 0.34
  source: "handbook values for pure copper (ASM Handbook Vol. 2)"
