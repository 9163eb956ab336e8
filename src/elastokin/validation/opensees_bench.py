"""elastokin against OpenSees, printed and timed: the largest differences over the circle's
poses (``python -m elastokin.validation.opensees_bench``) and the timings of the same fixed-pose
analyses in both programs (``benchmarks/run.py``)."""

from __future__ import annotations

import numpy as np

from .elastokin_side import elastokin_at_pose, elastokin_tip_forces
from .opensees_model import OpenSeesRobot, single_threaded_blas
from .poses import CIRCLE_POSES, case_at_pose, pose_structure


def _rel(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def main(fine: int = 32) -> None:
    """Print the largest differences between elastokin and OpenSees over the circle's four
    poses (``python -m elastokin.validation.opensees_bench``). elastokin uses 4 elements per link
    (hermite5 also 16); OpenSees the same mesh for hermite3 and 8, 16, ``fine`` elements and
    the Richardson extrapolation of 8 and 16 for hermite5."""
    from elastokin.solve import case as solver
    from elastokin.solve import modal, newmark

    n_modes = 6

    def frequencies(case):
        _, M, K, _, _ = elastokin_at_pose(case)
        return modal.natural_frequencies(K.to_dense(), M.to_dense(), n_modes)

    print(f"{'section':8} {'elastokin':13} {'OpenSees':16} {'max |Δf|/f':>11} "
          f"{'Δp':>9} {'Δθ':>9} {'tip F':>9}")
    for radius in (0.020, 0.002):
        for element, meshes in (("hermite3", (4,)), ("hermite5", (8, 16, fine))):
            worst = {}
            for angle in CIRCLE_POSES.values():
                case = case_at_pose(angle, radius, element, 4)
                asm, M, K, _, u = elastokin_at_pose(case)
                f_ek = {4: modal.natural_frequencies(K.to_dense(), M.to_dense(), n_modes)}
                st = pose_structure(case)
                f_os = {f"{n} el.": OpenSeesRobot(st, n).frequencies(n_modes) for n in meshes}
                pairs = [(4, key) for key in f_os]
                if element == "hermite5":
                    f_os["Richardson 8,16"] = f_os["16 el."] + (f_os["16 el."]
                                                                - f_os["8 el."]) / 15
                    f_ek[16] = frequencies(case_at_pose(angle, radius, element, 16))
                    pairs += [(4, "Richardson 8,16"), (16, "Richardson 8,16")]
                res = OpenSeesRobot(st, meshes[0]).static_gravity()
                static = (_rel(res.platform[:3], u[:3]), _rel(res.platform[3:], u[3:6]),
                          _rel(res.tip_force, elastokin_tip_forces(asm, u)))
                for n_ek, key in pairs:
                    w = worst.setdefault((n_ek, key), [0.0, 0.0, 0.0, 0.0])
                    w[0] = max(w[0], float(np.abs(f_ek[n_ek] / f_os[key] - 1).max()))
                    if n_ek == 4:
                        w[1:] = np.maximum(w[1:], static)
            for (n_ek, key), (df, dp, dth, dF) in worst.items():
                tail = (f"{dp:9.1e} {dth:9.1e} {dF:9.1e}" if n_ek == 4 and key == f"{meshes[0]} el."
                        else "")
                print(f"{radius * 1e3:5.0f} mm {element} {n_ek:2d} el. {key:16} {df:11.2e} "
                      + tail)

    force = np.array([200.0, -150.0, -400.0, 20.0, -10.0, 15.0])
    for radius in (0.020, 0.002):
        case = case_at_pose(0.0, radius, "hermite3", 4)
        asm, M, K, _, _ = elastokin_at_pose(case)
        f = modal.natural_frequencies(K.to_dense(), M.to_dense(), 2)
        integ = case.integration
        for damped in (False, True):
            a, b = solver.rayleigh_coefficients(case.damping.ratios, f) if damped else (0, 0)
            C = a * M + b * K if damped else None
            Qf = np.zeros(asm.n_dof)
            Qf[:6] = force
            z = np.zeros(asm.n_dof)
            system = (M, C, K, Qf)
            h_ek = newmark.integrate(lambda k, s=system: s, 1000, integ.time_step, z, z,
                                     beta=integ.beta, gamma=integ.gamma,
                                     a0_initial=z).displacement[:, :6]
            h_os = OpenSeesRobot(pose_structure(case), 4).step_response(
                force, integ.time_step, 1000, beta=integ.beta, gamma=integ.gamma,
                rayleigh=(a, b))
            print(f"transient {radius * 1e3:.0f} mm {'Rayleigh' if damped else 'undamped'}: "
                  f"max |Δ|/peak  Δp {_rel(h_os[:, :3], h_ek[:, :3]):.1e}  "
                  f"Δθ {_rel(h_os[:, 3:], h_ek[:, 3:]):.1e}  (peak |Δp| "
                  f"{np.abs(h_ek[:, :3]).max():.3e} m)")


def benchmark_against_opensees(*, n_steps: int = 1000, n_modes: int = 6, repeat: int = 5,
                               radius: float = 0.020, n_elements: int = 4) -> dict:
    """Timings of elastokin and OpenSeesPy on the same fixed-pose analyses, measured in this run.

    The structure is the reference case frozen at the circle's home pose (:func:`case_at_pose`),
    ``n_elements`` per link, BLAS on one thread.

    * Transient: ``n_steps`` Newmark steps (the case's β, γ and time step) from rest under a
      sudden platform load, with the case's Rayleigh damping (ratios at the first two
      frequencies). OpenSees (:meth:`OpenSeesRobot.step_response`: builds its model, then
      factors K̂ once, ``-factorOnce``); elastokin builds its assembler along the
      ``n_steps + 1`` instants and re-evaluates, assembles and factors its matrices at every
      step (the :class:`~elastokin.fe.ked_step.KedStep` path of ``simulate``).
    * Modal: the lowest ``n_modes`` frequencies, each program from the case's raw data
      (OpenSees: model, assembly, constraint elimination, dense ``eigh``,
      :meth:`OpenSeesRobot.frequencies`; elastokin: kinematics, assembler,
      :func:`elastokin.solve.case.frequencies_at`).

    elastokin runs with ``hermite3``, the discretization OpenSees has (the results agree to
    round-off, reported as a check), and with the paper's ``hermite5``.

    Returns
    -------
    dict
        Seconds (medians of ``repeat`` runs), ``*_speedup`` = OpenSees time / elastokin time
        (> 1: elastokin is faster), and the largest relative differences of the hermite3
        results from OpenSees'.
    """
    import time as clock

    from elastokin.solve import case as solver
    from elastokin.solve.newmark import Rayleigh, integrate

    def median_time(fn) -> float:
        fn()                                        # warm up: imports, caches, compiled code
        times = []
        for _ in range(repeat):
            start = clock.perf_counter()
            fn()
            times.append(clock.perf_counter() - start)
        return float(np.median(times))

    force = np.array([200.0, -150.0, -400.0, 20.0, -10.0, 15.0])
    cases = {kind: case_at_pose(0.0, radius, kind, n_elements) for kind in ("hermite3",
                                                                              "hermite5")}
    integ = cases["hermite3"].integration
    dt = integ.time_step
    out, results = {}, {}
    with single_threaded_blas():
        robot = OpenSeesRobot(pose_structure(cases["hermite3"]), n_elements)
        a, b = solver.rayleigh_coefficients(cases["hermite3"].damping.ratios,
                                            robot.frequencies(2))

        def opensees_transient():
            results["opensees_transient"] = robot.step_response(
                force, dt, n_steps, beta=integ.beta, gamma=integ.gamma, rayleigh=(a, b))

        def opensees_modal():
            structure = pose_structure(cases["hermite3"])
            results["opensees_modal"] = OpenSeesRobot(structure, n_elements).frequencies(n_modes)

        def elastokin_transient(kind):
            case = cases[kind]
            time = dt * np.arange(n_steps + 1)
            poses = solver.nominal_motion(case, time)
            asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
            load, zero = np.zeros(asm.n_dof), np.zeros(asm.n_dof)
            load[:6] = force
            damping = Rayleigh(a, b)
            history = integrate(lambda k: asm.step(k, damping, load), n_steps, dt, zero, zero,
                                beta=integ.beta, gamma=integ.gamma, a0_initial=zero)
            results[f"{kind}_transient"] = history.displacement[:, :6]

        def elastokin_modal(kind):
            case = cases[kind]
            time = np.array([0.0])
            poses = solver.nominal_motion(case, time)
            asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
            results[f"{kind}_modal"] = solver.frequencies_at(asm, [0], n_modes, time)[0]

        out["opensees_transient_s"] = median_time(opensees_transient)
        out["opensees_modal_s"] = median_time(opensees_modal)
        for kind in cases:
            out[f"elastokin_{kind}_transient_s"] = median_time(
                lambda kind=kind: elastokin_transient(kind))
            out[f"elastokin_{kind}_modal_s"] = median_time(lambda kind=kind: elastokin_modal(kind))
    for kind in cases:
        out[f"transient_speedup_{kind}"] = (out["opensees_transient_s"]
                                            / out[f"elastokin_{kind}_transient_s"])
        out[f"modal_speedup_{kind}"] = out["opensees_modal_s"] / out[f"elastokin_{kind}_modal_s"]
    out["transient_max_relative_difference_hermite3"] = _rel(results["hermite3_transient"],
                                                             results["opensees_transient"])
    out["modal_max_relative_difference_hermite3"] = _rel(results["hermite3_modal"],
                                                         results["opensees_modal"])
    return out


if __name__ == "__main__":
    main()
