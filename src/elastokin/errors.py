"""Exceptions raised by elastokin.

Every error that a user can cause (a bad configuration, a pose outside the workspace, a singular
configuration) derives from :class:`ElastokinError`, so the command line can turn it into one clear
line and a non-zero exit status.
"""


class ElastokinError(Exception):
    """Base class of the errors that bad input can cause."""


class ConfigError(ElastokinError, ValueError):
    """An invalid configuration: the message names the key, the value and what was expected."""


class WorkspaceError(ElastokinError, ValueError):
    """A pose outside the workspace: stroke, RPS-plane constraint or singularity, at a named time and limb."""


class SingularConfigurationError(ElastokinError, ArithmeticError):
    """A singular or non-positive-definite system matrix (a mechanism that is not held)."""


class OutputPathError(ElastokinError, OSError):
    """An output path that cannot be written: checked before any work is done."""


class InputFileError(ElastokinError, OSError):
    """A file to be read that is missing or unreadable (e.g. a truncated netCDF dataset)."""


class ConfigWarning(UserWarning):
    """A configuration that is valid but unusual (e.g. a material whose G, E and ν disagree)."""


class NumericalRangeError(ElastokinError, ArithmeticError):
    """A case whose numbers leave the range of double precision (its results would overflow)."""
