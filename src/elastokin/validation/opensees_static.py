"""One static step of an OpenSees model, as the cross-checks run it."""

from __future__ import annotations

__all__ = ["static_step"]


def static_step(ops, what: str, *, algorithm: str = "Linear", tolerance: float = 1e-12,
                iterations: int = 6) -> None:
    """Solve the loads defined on ``ops`` in one static step (``LoadControl`` 1.0, dense
    ``FullGeneral`` system, ``NormDispIncr`` test of ``tolerance`` in ``iterations``), with
    the constraint handler and numberer already set: ``Linear`` for a linear model, ``Newton``
    where the geometric transformation makes it nonlinear (``PDelta``).

    Raises
    ------
    RuntimeError
        OpenSees reports a failed analysis: "OpenSees static analysis of ``what`` failed".
    """
    ops.system("FullGeneral")
    ops.test("NormDispIncr", tolerance, iterations)
    ops.algorithm(algorithm)
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise RuntimeError(f"OpenSees static analysis of {what} failed")
