"""The trajectory of a case marched in blocks of instants: the loads, the Newmark steps
(:class:`~elastokin.solve.compiled.NewmarkSteps`), the energy terms
(:func:`~elastokin.solve.energy_pass.add_energy_terms`) and the stresses
(:func:`~elastokin.solve.stress.stress_history`) of one block at a time.

Only the outputs grow with the path: the platform's error, the stresses, the energy terms and
the states asked for (``keep``). The full states of the system live in a window of the
block's instants and the two before it, which the next block reuses. The arithmetic is that
of the whole-history functions, in the same order, so the results are the same to the last
bit (tests/test_compiled.py). Fresh memory is slow to touch on some machines (9 ms/MB
measured on a virtual machine); a 30,000-step path kept 123 MB of states and 41 MB of loads
before.

With two threads, a block's reductions (energy terms, stresses) and the next block's loads
run on a second thread while the main one integrates: the compiled kernels release the GIL
(``nogil``), and the two windows of states take turns, so a window is refilled only once its
block is reduced.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..fe.system import BLOCK_INSTANTS, SystemAssembler
from .compiled import NewmarkSteps
from .energy_pass import add_energy_terms, balance_of_terms
from .newmark import EnergyBalance, NewmarkResult, Rayleigh
from .stress import StressFormula, stress_history


@dataclass(frozen=True)
class MarchedPath:
    """What :func:`march` keeps of a trajectory of n_t instants.

    ``platform`` the histories of the platform's six DOF h_0 (its error from the nominal
    pose: m and rad, and their rates), each (n_t, 6); ``balance`` the energy balance;
    ``equivalent_stress`` (n_t, n_l, n_s), Pa; ``least_axial_strain`` (n_t, n_l), each link's
    least u′ over its stations; ``kept_steps`` (n_k,) and ``kept_states`` (n_k, n_dof) the
    full displacement vectors at the instants asked for.
    """

    platform: NewmarkResult
    balance: EnergyBalance
    equivalent_stress: np.ndarray
    least_axial_strain: np.ndarray
    kept_steps: np.ndarray
    kept_states: np.ndarray


def march(asm: SystemAssembler, dt: float, u0, v0, a0, *, beta: float, gamma: float,
          damping: Rayleigh | None, E: float, G: float, r: float,
          formula: StressFormula = "exact", keep=(),
          progress: Callable[[int], None] | None = None, block: int = BLOCK_INSTANTS,
          threads: int = 1, pool: ThreadPoolExecutor | None = None) -> MarchedPath:
    """Integrate the KED system of ``asm`` over every instant of its history and reduce it as
    it goes: the same results as :func:`~elastokin.solve.compiled.integrate_trajectory`,
    :func:`~elastokin.solve.energy_pass.energy_balance_trajectory` and
    :func:`~elastokin.solve.stress.stress_history` on the whole history.

    Parameters
    ----------
    asm : SystemAssembler
    dt : float
        Time step, s.
    u0, v0, a0 : array_like (n_dof,)
        Initial state and acceleration.
    beta, gamma : float
        Newmark parameters.
    damping : Rayleigh or None
    E, G : float
        Young's and shear moduli of the links, Pa.
    r : float
        Section radius, m.
    formula : {"exact", "paper"}
        The stress formula (:func:`~elastokin.solve.stress.equivalent_stress`).
    keep : array_like of int
        Instants whose full displacement vectors to keep.
    progress : callable, optional
        Called with the last instant done after each block.
    block : int
        Instants a block.
    threads : int
        1: every block integrated and then reduced, in turn. 2 or more: each block's
        reductions (energy terms, stresses, kept states) run on a second thread while the
        next block is integrated, in two windows of states that take turns. The same
        arithmetic in the same order: the results are identical to the last bit.
    pool : ThreadPoolExecutor, optional
        The second thread, when the caller has one (of one worker: the blocks are reduced in
        turn); then ``threads`` is not used and the pool is left running. Work the caller
        queued before the march delays the reductions, not the integration: the loads of a
        block that the worker has not started are computed on the main thread.

    Raises
    ------
    SingularConfigurationError
        K̂ is not positive definite at some step.
    """
    n_t, n = asm.structure.n_instants, asm.n_dof
    steps = NewmarkSteps(asm, dt, beta, gamma, damping)
    # a window: rows of instants origin … origin + block + 1 (U, V, A, loads)
    if pool is not None and getattr(pool, "_max_workers", 1) != 1:
        raise ValueError(f"pool: expected an executor of one worker (the reductions add into "
                         f"the same rows in turn), got {pool._max_workers} workers")
    own_pool = pool is None and threads > 1
    if own_pool:
        pool = ThreadPoolExecutor(max_workers=1)
    windows = [tuple(np.empty((block + 2, n)) for _ in range(4))
               for _ in range(1 if pool is None else 2)]
    U, V, A, loads = windows[0]
    U[0], V[0], A[0] = u0, v0, a0
    loads[0] = asm.loads(instants=slice(0, 1))[0]
    platform = [np.empty((n_t, 6)) for _ in range(3)]
    terms = np.zeros((n_t, 7))
    n_l = asm.structure.element_length.shape[1]
    sigma = np.empty((n_t, n_l, asm.link.station_fraction.size))
    least_axial = np.empty((n_t, n_l))
    keep = np.unique(np.asarray(keep, dtype=int))
    kept = np.empty((keep.size, n))

    def reduce(window, origin: int, energy_from: int, energy_to: int, reduced_from: int,
               last: int) -> int:
        U, V, A, loads = window
        add_energy_terms(asm, damping, U, V, A, loads, origin, energy_from, energy_to, terms)
        rows = slice(reduced_from - origin, last + 1 - origin)
        instants = np.arange(reduced_from, last + 1)
        sigma[instants], least_axial[instants] = stress_history(
            asm, U[rows], instants, E=E, G=G, r=r, formula=formula, block=block)
        for history, states in zip(platform, (U, V, A)):
            history[instants] = states[rows, :6]
        here = (keep >= reduced_from) & (keep <= last)
        kept[here] = U[keep[here] - origin]
        return last

    def block_instants(first: int) -> slice:
        """The instants of the block that starts from instant ``first`` (its own excluded)."""
        return slice(first + 1, min(first + block, n_t - 1) + 1)

    def block_loads(first: int) -> Future:
        """The loads of the block that starts from instant ``first``: at once, or (with the
        second thread) as a job of that thread while the block before is integrated."""
        return beside(pool, asm.loads, instants=block_instants(first))

    def taken(upcoming: Future, first: int) -> np.ndarray:
        """The loads of ``upcoming``; where the second thread has not started them (it is
        busy with other work of the caller), computed here instead. They write nothing
        shared, so either thread may compute them."""
        if upcoming.cancel():
            return asm.loads(instants=block_instants(first))
        return upcoming.result()

    pending = []                              # the blocks being reduced (at most two)
    upcoming = None
    try:
        origin, first, turn = 0, 0, 0
        energy_from = reduced_from = 0           # the first instants not yet reduced
        upcoming = block_loads(first)
        while True:
            window = windows[turn]
            U, V, A, loads = window
            last = min(first + block, n_t - 1)
            loads[first + 1 - origin:last + 1 - origin] = taken(upcoming, first)
            upcoming = block_loads(last) if last < n_t - 1 else None
            if last > first:
                steps.run(first, last, U, V, A, loads, origin)
            # an instant's energy terms need its neighbours: the last one waits for the next
            # block
            energy_to = last if last < n_t - 1 else n_t
            pending.append(beside(pool, reduce, window, origin, energy_from, energy_to,
                                  reduced_from, last))
            while pending and pending[0].done():         # the blocks reduced, in order
                _done(pending.pop(0).result(), progress)
            energy_from, reduced_from = energy_to, last + 1
            if last == n_t - 1:
                break
            # the next block starts from `last`, whose energy needs `last − 1`: those two rows
            # open the next window, once the block that used it last is reduced (the
            # reductions run in turn on the one worker: they add into the same rows of terms)
            turn = (turn + 1) % len(windows)
            if len(pending) > 1:
                _done(pending.pop(0).result(), progress)
            for states, following in zip(window, windows[turn]):
                following[:2] = states[last - 1 - origin:last + 1 - origin]
            origin, first = last - 1, last
        while pending:
            _done(pending.pop(0).result(), progress)
    finally:
        # after a failure: no job of this march left running
        jobs = [*pending, *([upcoming] if upcoming is not None else [])]
        for job in jobs:
            job.cancel()
        for job in jobs:
            if not job.cancelled():
                job.exception()
        if own_pool:
            pool.shutdown(wait=True)
    return MarchedPath(NewmarkResult(*platform), balance_of_terms(terms), sigma, least_axial,
                       keep, kept)


def beside(pool: ThreadPoolExecutor | None, fn, *args, **kwargs) -> Future:
    """``fn(*args, **kwargs)`` on the pool's thread, or at once without a pool (its error
    raised here, its result in a finished future)."""
    if pool is not None:
        return pool.submit(fn, *args, **kwargs)
    done = Future()
    done.set_result(fn(*args, **kwargs))
    return done


def _done(last: int, progress: Callable[[int], None] | None) -> None:
    if progress is not None:
        progress(last)
