"""elastokin: kineto-elastodynamic (KED) analysis of flexible parallel robots.

>>> import elastokin
>>> case = elastokin.load_case("config/reference.yaml", ["section.radius=0.002"])  # doctest: +SKIP
>>> ds = elastokin.run(case, "case.nc")                                           # doctest: +SKIP
"""

__version__ = "0.1.0"

from .config import Case, build_case, load_case
from .errors import (
    ConfigError,
    ElastokinError,
    SingularConfigurationError,
    WorkspaceError,
)

__all__ = [
    "Case", "ConfigError", "ElastokinError", "SingularConfigurationError", "WorkspaceError",
    "build_case", "load_case", "run", "simulate",
]


def simulate(case, progress=None):
    """Simulate ``case``; see :func:`elastokin.solver.simulate`."""
    from .solver import simulate as _simulate

    return _simulate(case, progress=progress)


def run(case, output=None, progress=None):
    """Simulate ``case`` (a :class:`Case` or a path to its YAML file) and return its dataset;
    also write it atomically to ``output`` (netCDF) when given."""
    from .dataset import to_dataset, write_dataset

    if not isinstance(case, Case):
        case = load_case(case)
    ds = to_dataset(case, simulate(case, progress=progress))
    if output is not None:
        write_dataset(ds, output)
    return ds
