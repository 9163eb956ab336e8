"""The compiler of the package's kernels: numba's ``njit``, or without numba a stand-in that
leaves the functions as plain Python (correct, but slow).

Kernels are compiled with ``@njit(cache=True)``: the machine code is cached on disk beside
their module, so only the first run of an installation compiles. Importing this module imports
numba, so the modules that define kernels are imported only where a kernel is called, and
``import elastokin`` stays cheap.
"""

from __future__ import annotations

try:
    from numba import njit
except ImportError:                       # pragma: no cover - numba is a declared dependency
    def njit(*args, **kwargs):
        """No numba: run the kernels as plain Python."""
        if args and callable(args[0]):
            return args[0]
        return lambda fn: fn

__all__ = ["njit"]
