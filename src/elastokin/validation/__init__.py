"""Independent cross-checks of elastokin against other programs (not part of the solver).

:mod:`elastokin.validation.opensees_model` builds, in OpenSeesPy, the instantaneous structure that
elastokin analyses at a fixed pose, and extracts the matching elastokin quantities;
:mod:`elastokin.validation.crosscheck` turns every comparison (OpenSees, convergence, energy balance) into
datasets with the tolerance and verdict of each, for the report's validation chapter.
"""
