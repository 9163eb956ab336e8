"""Solving a case: Newmark integration (:mod:`.newmark`), modal analysis (:mod:`.modal`),
stress recovery (:mod:`.stress`), the case solver (:mod:`.case`), its dataset
(:mod:`.dataset`), one case from file to dataset (:mod:`.run`), workspace maps (:mod:`.workspace`), the whole trajectory in compiled code (:mod:`.compiled`) and the mesh and time-step
convergence studies (:mod:`.convergence`).
"""
