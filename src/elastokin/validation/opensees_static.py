"""One linear static step of an OpenSees model, as the cross-checks run it."""

from __future__ import annotations

__all__ = ["linear_static"]


def linear_static(ops, what: str) -> None:
    """Solve the loads defined on ``ops`` in one linear static step (``LoadControl`` 1.0, dense
    ``FullGeneral`` system), with the constraint handler and numberer already set.

    Raises
    ------
    RuntimeError
        OpenSees reports a failed analysis: "OpenSees static analysis of ``what`` failed".
    """
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-12, 6)
    ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise RuntimeError(f"OpenSees static analysis of {what} failed")
