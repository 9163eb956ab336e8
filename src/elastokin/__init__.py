"""elastokin: kineto-elastodynamic (KED) analysis of flexible parallel robots.

>>> import elastokin
>>> case = elastokin.load_case("config/reference.yaml", ["section.radius=0.002"])  # doctest: +SKIP
>>> ds = elastokin.run(case, "case.nc")                                           # doctest: +SKIP

The package's folders are the parts of the model, each depending only on those before it:

* ``model/``: the robot and its motion (configuration, materials, mechanism, trajectory,
  kinematics);
* ``fe/``: beam finite elements, their assembly into the structure of a pose, block-arrow linear
  algebra and its compiled kernels;
* ``solve/``: Newmark integration, modal analysis, stress recovery, the case solver and its
  dataset;
* ``study/``: study specification, sweeps, trend indicators and claims;
* ``validation/``: cross-checks against OpenSeesPy and the convergence and balance checks;
* ``present/``: figures and the report, from datasets and tables only;
* ``io/`` and the modules :mod:`elastokin.quantities`, :mod:`elastokin.errors`: shared by all.

The names below are imported when first used, so ``import elastokin`` stays light.
"""

import logging

from ._version import __version__
from .errors import (
    ConfigError,
    ElastokinError,
    NumericalRangeError,
    SingularConfigurationError,
    WorkspaceError,
)

__all__ = [
    "Case", "ConfigError", "ElastokinError", "NumericalRangeError", "SingularConfigurationError",
    "WorkspaceError",
    "__version__", "build_case", "load_case", "run", "run_study", "simulate",
]

# a library logs, the application shows: no output unless a handler is configured
logging.getLogger("elastokin").addHandler(logging.NullHandler())

_LAZY = {
    "Case": "elastokin.model.config",
    "build_case": "elastokin.model.config",
    "load_case": "elastokin.model.config",
    "simulate": "elastokin.solve.case",
    "run": "elastokin.solve.run",
    "run_study": "elastokin.pipeline",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'elastokin' has no attribute {name!r}")
