"""Solving a case: Newmark integration (:mod:`.newmark`), modal analysis (:mod:`.modal`),
stress recovery (:mod:`.stress`), the case solver (:mod:`.case`), its dataset
(:mod:`.dataset`), one case from file to dataset (:mod:`.run`) and the mesh and time-step
convergence studies (:mod:`.convergence`).
"""
