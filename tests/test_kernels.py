"""The compiled kernels and the fast paths built on them, against plain dense numpy.

Truths used: LAPACK (numpy's dense Cholesky, solve and products) on the same random SPD
band and block-arrow matrices; the assembled dense M_q, K_q (``SystemAssembler.matrices``) and
the dense ``MatrixStep`` Newmark path on the reference case; the closed-form spectrum of a spring
chain (ω_j = 2 √(k/m) sin(jπ / 2(n+1))). Tolerances are round-off: relative 1e-12 on
products, 1e-10 on solves of these well-conditioned random systems, and where the reference
case's conditioning enters (its K spans ~12 decades) the measured difference with a margin.
No test asserts a time.
"""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import elastokin
from elastokin.errors import SingularConfigurationError
from elastokin.fe import kernels
from elastokin.fe.arrow import ArrowMatrix, BandedArrow, lower_band
from elastokin.solve import case as solver
from elastokin.solve.modal import DENSE_LIMIT, natural_frequencies
from elastokin.solve.newmark import MatrixStep, Rayleigh, integrate

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"


def random_band_spd(rng, n, w):
    """A random SPD matrix (n, n) of half-bandwidth w, diagonally dominant."""
    A = np.zeros((n, n))
    for d in range(1, w + 1):
        v = rng.normal(size=n - d)
        A += np.diag(v, -d) + np.diag(v, d)
    A += np.diag(np.abs(A).sum(axis=1) + rng.uniform(0.5, 2.0, n))
    return A


def random_banded_arrow(rng, n_bodies=4, n=13, w=3, h=6, leading_zero_rows=0):
    """(dense A, BandedArrow) of a random SPD block-arrow matrix with banded bodies; the
    coupling of each body is zero in its first ``leading_zero_rows`` rows (as a link's)."""
    bodies = np.stack([random_band_spd(rng, n, w) for _ in range(n_bodies)])
    coupling = 0.3 * rng.normal(size=(n_bodies, n, h))
    coupling[:, :leading_zero_rows] = 0.0
    X = rng.normal(size=(h, h))
    head = X @ X.T + h * np.eye(h)
    arrow = ArrowMatrix(head, coupling, bodies)
    # make the whole SPD: the Schur complement must be positive definite
    schur = head - sum(c.T @ np.linalg.solve(b, c) for c, b in zip(coupling, bodies))
    shift = max(0.0, -np.linalg.eigvalsh(schur).min()) + 1.0
    arrow = ArrowMatrix(head + shift * np.eye(h), coupling, bodies)
    return arrow.to_dense(), BandedArrow.from_arrow(arrow)


# --- band matrices ----------------------------------------------------------------------

@pytest.mark.parametrize("n, w", [(1, 0), (7, 1), (30, 5), (40, 17), (6, 9)])
def test_band_cholesky_and_solve_equal_dense_lapack(n, w):
    rng = np.random.default_rng(n + w)
    A = random_band_spd(rng, n, min(w, n - 1))
    band = lower_band(A, w)
    assert band.shape == (n, w + 1)
    L = band.copy()
    assert kernels.band_cholesky(L) == 0
    dense_L = np.linalg.cholesky(A)
    np.testing.assert_allclose(lower_band(dense_L, w), L, rtol=1e-12, atol=1e-14)
    b = rng.normal(size=n)
    np.testing.assert_allclose(kernels.band_solve(L, b), np.linalg.solve(A, b), rtol=1e-10)
    y = np.zeros(n)
    kernels.sym_band_matvec(band, b, y)
    np.testing.assert_allclose(y, A @ b, rtol=1e-12, atol=1e-13)


def test_band_cholesky_reports_the_first_non_positive_pivot():
    A = random_band_spd(np.random.default_rng(1), 10, 2)
    A[4, 4] = -1.0
    assert kernels.band_cholesky(lower_band(A, 2)) == 5        # 1 + the column


# --- block-arrow matrices ---------------------------------------------------------------

@pytest.mark.parametrize("leading_zero_rows", [0, 9])
def test_banded_arrow_solve_factor_and_product_equal_dense(leading_zero_rows):
    rng = np.random.default_rng(7 + leading_zero_rows)
    A, arrow = random_banded_arrow(rng, leading_zero_rows=leading_zero_rows)
    x = rng.normal(size=A.shape[0])
    X = rng.normal(size=(A.shape[0], 3))
    np.testing.assert_array_equal(arrow.to_dense(), A)
    np.testing.assert_array_equal(arrow.to_sparse().toarray(), A)
    np.testing.assert_array_equal(arrow.diagonal(), np.diag(A))
    np.testing.assert_allclose(arrow @ x, A @ x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(arrow @ X, A @ X, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(arrow.solve(x), np.linalg.solve(A, x), rtol=1e-10)
    np.testing.assert_allclose(arrow.solve(X), np.linalg.solve(A, X), rtol=1e-10)
    np.testing.assert_allclose(arrow.factor().solve(x), np.linalg.solve(A, x), rtol=1e-10)
    d = rng.uniform(0.1, 10, A.shape[0])
    np.testing.assert_allclose(arrow.scaled(d).to_dense(), d[:, None] * A * d, rtol=1e-15)
    _, _, start, S, status = kernels.arrow_factor(arrow.head, arrow.coupling, arrow.band)
    assert status == 0 and np.all(start == leading_zero_rows)
    # S is the Cholesky factor of the Schur complement of the bodies
    body = slice(6, None)
    schur = A[:6, :6] - A[:6, body] @ np.linalg.solve(A[body, body], A[body, :6])
    np.testing.assert_allclose(S @ S.T, schur, rtol=1e-10)


def test_banded_arrow_refuses_a_matrix_that_is_not_positive_definite():
    rng = np.random.default_rng(3)
    A, arrow = random_banded_arrow(rng)
    body_pivot = BandedArrow(arrow.head, arrow.coupling, arrow.band.copy())
    body_pivot.band[2, 5, 0] = -1.0                     # a body that is not positive definite
    # positive definite bodies, but an indefinite Schur complement onto the head
    schur = BandedArrow(arrow.head - 2 * np.linalg.eigvalsh(arrow.head).max() * np.eye(6),
                        arrow.coupling, arrow.band)
    for bad in (body_pivot, schur):
        with pytest.raises(SingularConfigurationError, match="not positive definite"):
            bad.solve(np.ones(A.shape[0]))
        with pytest.raises(SingularConfigurationError, match="not positive definite"):
            bad.factor()


def test_a_scaled_block_scattered_from_the_band_is_that_of_the_dense_matrix():
    # the definition: (D A D)[idx, idx], D = diag(d), each lower entry (d_i A_ij) d_j, mirrored
    rng = np.random.default_rng(17)
    A, banded = random_banded_arrow(rng, leading_zero_rows=5)
    d = rng.uniform(0.5, 2.0, A.shape[0])
    for idx in (np.arange(A.shape[0]), np.sort(rng.choice(A.shape[0], 23, replace=False))):
        block = banded.scaled_block(d, idx)
        sub, di = A[np.ix_(idx, idx)], d[idx]
        expected = np.tril(di[:, None] * sub * di)
        expected = expected + np.tril(expected, -1).T
        np.testing.assert_array_equal(block, expected)


def test_a_coupling_across_labels_is_found_in_the_band_storage():
    # the truth: a non-zero entry of the dense matrix between two labels
    rng = np.random.default_rng(18)
    A, banded = random_banded_arrow(rng, n_bodies=3, n=9, w=2)
    n = A.shape[0]
    for label in (np.zeros(n, int), np.arange(n) % 2, (np.arange(n) >= 6 + 9).astype(int)):
        expected = bool(np.count_nonzero(A[label[:, None] != label[None, :]]))
        assert banded.couples(label) is expected
    # body 1 without coupling to the head: a block of its own
    coupling = banded.coupling.copy()
    coupling[1] = 0.0
    free = BandedArrow(banded.head, coupling, banded.band)
    label = np.zeros(n, int)
    label[6 + 9:6 + 18] = 1
    assert not free.couples(label) and banded.couples(label)


def test_banded_and_dense_matrices_give_the_same_frequencies_bit_for_bit():
    # one scaled pencil, formed from the band or from the dense matrix, and its blocks: body 1
    # uncoupled from the head is a block of its own
    from elastokin.solve.modal import UncoupledBlocks

    rng = np.random.default_rng(19)
    K, Kb = random_banded_arrow(rng, n_bodies=3, n=9, w=2)
    M, Mb = random_banded_arrow(rng, n_bodies=3, n=9, w=2)
    for Ab in (Kb, Mb):
        Ab.coupling[1] = 0.0
    K, M = Kb.to_dense(), Mb.to_dense()
    blocks = UncoupledBlocks()
    f_banded = natural_frequencies(Kb, Mb, 8, blocks=blocks)
    assert [len(b) for b in blocks.blocks] == [24, 9]
    np.testing.assert_array_equal(f_banded, natural_frequencies(K, M, 8))
    # and the whole pencil's lowest, unsplit (LAPACK's generalized eigh)
    whole = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[:8]) / (2 * np.pi)
    np.testing.assert_allclose(f_banded, whole, rtol=1e-10)
    # a coupling at the next pose: the kept blocks no longer hold and are found anew
    Kb.coupling[1, -1, 0] = 0.1
    f = natural_frequencies(Kb, Mb, 8, blocks=blocks)
    assert len(blocks.blocks) == 1
    np.testing.assert_array_equal(f, natural_frequencies(Kb.to_dense(), M, 8))


# --- the reference case: fast paths against the dense reference path ---------------------

def reference_assembler(overrides=(), n_steps=40):
    case = elastokin.load_case(REFERENCE, list(overrides))
    t = case.integration.time_step * np.arange(n_steps + 1)
    poses = solver.nominal_motion(case, t)
    return case, solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])


#: Compliant joints (docs/model.md §4.7): every joint a spring, the link vectors longer.
JOINTS = ("model.joint_stiffness.clamp_translation=1e8", "model.joint_stiffness.clamp_rotation=1e5",
          "model.joint_stiffness.spherical_translation=2e8")


@pytest.mark.parametrize("joints", [(), JOINTS, JOINTS[1:2], JOINTS[2:]],
                         ids=["rigid", "compliant joints", "clamp rotation", "spherical"])
@pytest.mark.parametrize("element", ["hermite5", "hermite3"])
def test_combined_matrices_and_products_equal_the_assembled_ones(element, joints):
    # the power-stack assembly (one product per step) and the products kernel against the
    # dense diagonal scaling of the reference matrices (SystemAssembler.matrices)
    _, asm = reference_assembler([f"discretization.element={element}", *joints])
    rng = np.random.default_rng(11)
    x = rng.normal(size=(3, asm.n_dof))
    damping = Rayleigh(17.2, 1.75e-5)
    assert asm.banded_matrices(0)[1].half_bandwidth == (5 if element == "hermite5" else 3)
    for k in (0, 17, 40):
        M, K = asm.matrices(k)
        Mb, Kb = asm.banded_matrices(k)
        for A, B in ((M, Mb), (K, Kb)):
            D = A.to_dense()
            np.testing.assert_allclose(B.to_dense(), D, rtol=1e-12, atol=1e-15 * np.abs(D).max())
        dense = MatrixStep(M.to_dense(), damping, K.to_dense(), asm.load(k))
        fast = asm.step(k, damping)
        ref = dense.apply(*x)
        np.testing.assert_allclose(fast.apply(*x), ref, rtol=1e-12,
                                   atol=1e-14 * np.abs(ref).max())
        ref = dense.apply(x[0], None, None)
        np.testing.assert_allclose(fast.apply(x[0], None, None), ref, rtol=1e-12,
                                   atol=1e-14 * np.abs(ref).max())
        A = dense.effective(4e6, 2e3, 1.0)
        np.testing.assert_allclose(fast.effective(4e6, 2e3, 1.0).to_dense(), A, rtol=1e-12,
                                   atol=1e-15 * np.abs(A).max())


@pytest.mark.parametrize("joints", [(), JOINTS], ids=["rigid", "compliant joints"])
@pytest.mark.parametrize("element", ["hermite5", "hermite3"])
def test_products_along_a_history_equal_the_assembled_matrices(element, joints):
    # the energy balance's batched products M_k X[k], K_k X[k] against the dense matrices
    _, asm = reference_assembler([f"discretization.element={element}", *joints])
    rng = np.random.default_rng(5)
    steps = np.array([0, 3, 17, 40, 40])
    X = rng.normal(size=(len(steps), asm.n_dof))
    for which in ("M", "K"):
        rows = asm.product(which, X, steps)
        for i, k in enumerate(steps):
            D = asm.matrices(k)[0 if which == "M" else 1].to_dense()
            ref = D @ X[i]
            np.testing.assert_allclose(rows[i], ref, rtol=1e-12, atol=1e-14 * np.abs(ref).max())
    with pytest.raises(ValueError, match="which = 'M' or 'K', got 'C'"):
        asm.product("C", X, steps)


@pytest.mark.parametrize("element", ["hermite5", "hermite3"])
def test_fast_integration_equals_the_dense_matrix_path(element):
    # the banded KedStep path against explicit dense matrices and LAPACK solves, re-evaluated
    # at every step along the reference circle. Measured for hermite5 (hermite3: 10–100 times
    # less), relative to the peak: 2e-11 in u, 1.2e-9 in u̇ and 1.6e-9 in ü, as for the dense
    # arrow path before the banded kernels: the conditioning of K̂ amplifies the different
    # round-off of the two solvers, and ü = a_0 (u_{n+1} − u_n) − … amplifies it by ~1/(ω dt)².
    case, asm = reference_assembler([f"discretization.element={element}"], 200)
    damping = Rayleigh(17.2, 1.75e-5)
    dt, loads = case.integration.time_step, asm.loads()
    u0 = np.zeros(asm.n_dof)
    fast = integrate(lambda k: asm.step(k, damping, loads[k]), 200, dt, u0, u0)

    def dense(k):
        M, K = asm.matrices(k)
        return MatrixStep(M.to_dense(), damping, K.to_dense(), loads[k])

    ref = integrate(dense, 200, dt, u0, u0)
    for name, tol in (("displacement", 1e-10), ("velocity", 1e-8), ("acceleration", 1e-8)):
        a, b = getattr(fast, name), getattr(ref, name)
        assert np.abs(a - b).max() < tol * np.abs(b).max(), name
        # the platform's DOF, the results: measured ≤ 2e-11
        assert np.abs(a[:, :6] - b[:, :6]).max() < 1e-9 * np.abs(b[:, :6]).max(), name


def test_sparse_modal_analysis_equals_the_dense_one():
    # above DENSE_LIMIT the banded matrices go to shift-invert Lanczos; the lowest frequencies
    # agree with the dense solver of the same scaled, inverted pencil to round-off (measured
    # 1e-12 at 16 elements; both are within 4e-12 of an extended-precision reference)
    _, asm = reference_assembler(["discretization.elements_per_link=16"], 2)
    assert asm.n_dof > DENSE_LIMIT
    M, K = asm.banded_matrices(0)
    f_sparse, shapes = natural_frequencies(K, M, 10, modes=True)
    f_dense = natural_frequencies(K.to_dense(), M.to_dense(), 10)
    np.testing.assert_allclose(f_sparse, f_dense, rtol=1e-11)
    Md, Kd = M.to_dense(), K.to_dense()
    np.testing.assert_allclose(shapes.T @ Md @ shapes, np.eye(10), atol=1e-10)
    np.testing.assert_allclose(shapes.T @ Kd @ shapes, np.diag((2 * np.pi * f_sparse) ** 2),
                               rtol=1e-8, atol=1e-6 * (2 * np.pi * f_sparse[-1]) ** 2)


def chain_arrow(n, k=1e3, m=2.0, stiff=None):
    """A fixed-fixed chain of n masses as a block-arrow matrix with one body (head = the
    first 6 masses); ``stiff`` multiplies the springs beyond the first two."""
    K = k * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    if stiff is not None:
        springs = np.full(n + 1, k)
        springs[2:] *= stiff
        K = np.diag(springs[:-1] + springs[1:]) - np.diag(springs[1:-1], 1) \
            - np.diag(springs[1:-1], -1)
    M = m * np.eye(n)

    def as_arrow(A):
        return BandedArrow.from_arrow(ArrowMatrix(A[:6, :6], A[None, 6:, :6], A[None, 6:, 6:]))

    return K, M, as_arrow(K), as_arrow(M)


def test_sparse_modal_analysis_of_a_spring_chain_has_the_closed_form_spectrum():
    n, k, m = 400, 1e3, 2.0
    _, _, K, M = chain_arrow(n, k, m)
    exact = 2 * np.sqrt(k / m) * np.sin(np.arange(1, 7) * np.pi / (2 * (n + 1))) / (2 * np.pi)
    np.testing.assert_allclose(natural_frequencies(K, M, 6), exact, rtol=1e-12)


def test_sparse_modal_analysis_keeps_the_soft_mode_beside_stiff_ones():
    # springs 1e9 times stiffer beyond the first two: the dense direct form would lose the
    # lowest frequency to ~ε·1e9; the inverted, scaled Lanczos keeps it to round-off
    Kd, Md, K, M = chain_arrow(300, stiff=1e9)
    f, f_dense = natural_frequencies(K, M, 3), natural_frequencies(Kd, Md, 3)
    assert f[0] == pytest.approx(f_dense[0], rel=1e-12)
    np.testing.assert_allclose(f, f_dense, rtol=1e-10)      # the stiff ones: measured 4e-12


def test_sparse_modal_analysis_refuses_a_stiffness_that_is_not_positive_definite():
    Kd, _, K, M = chain_arrow(400)
    lowest = np.linalg.eigvalsh(Kd)[0]
    bad = BandedArrow(K.head - 2 * lowest * np.eye(6), K.coupling, K.band)
    bad.band[0, :, 0] -= 2 * lowest                       # K − 2 λ_1 I: indefinite, diagonal > 0
    assert np.all(bad.diagonal() > 0)
    with pytest.raises(SingularConfigurationError, match="t = 1 s: .*not positive definite"):
        natural_frequencies(bad, M, 3, where="t = 1 s")


def test_sparse_modal_analysis_refuses_a_mass_that_is_not_positive_definite():
    _, _, K, M = chain_arrow(400)
    bad = BandedArrow(M.head, M.coupling, M.band.copy())
    bad.band[0, 50, 0] = -1.0
    with pytest.raises(SingularConfigurationError, match="mass matrix is not positive definite"):
        natural_frequencies(K, bad, 3)


@pytest.mark.parametrize("overrides", [(), ("discretization.element=hermite3",
                                            "model.shear_deformation=true"), JOINTS,
                                       ("discretization.elements_per_link=40",)])
def test_strains_in_blocks_equal_the_recovery_rows_applied_to_scaled_link_vectors(overrides):
    # the definition (docs/model.md §4.5): ε_s = Σ_i R_si ζ_i L_e^(d_i − order), each link
    # vector scaled entry by entry; the compiled pass over the rows grouped by power (which
    # skips the zeros of R) and the blocks of instants must give it to round-off, on short
    # links and on long ones (40 elements: 240 link DOF)
    from elastokin.fe import elements
    from elastokin.fe.assembly import STRAIN_ORDERS

    _, asm = reference_assembler(list(overrides), 30)
    rng = np.random.default_rng(3)
    steps = np.arange(31)
    q = rng.normal(size=(31, asm.n_dof)) * 1e-5
    zeta = asm.link_dofs(q, steps)
    d = asm.link.tiled(np.asarray(elements.layout(asm.link.kind).derivative_order, float))
    Le = asm.structure.element_length[steps][..., None]
    blocked = asm.strains(q, steps, block=7)
    whole = asm.strains(q, steps)
    for quantity, order in STRAIN_ORDERS.items():
        np.testing.assert_allclose(blocked[quantity], whole[quantity], rtol=0, atol=0)
        if asm.link.shear is None or quantity in ("axial_strain", "twist_rate"):
            ref = (zeta * Le ** (d - order)) @ asm.link.recovery[quantity].T
            np.testing.assert_allclose(whole[quantity], ref, rtol=1e-12,
                                       atol=1e-14 * np.abs(ref).max())


@pytest.mark.parametrize("overrides", [(), ("discretization.element=hermite3",
                                            "model.shear_deformation=true"), JOINTS])
def test_loads_and_stresses_in_blocks_equal_the_instant_by_instant_ones(overrides):
    # Q_q of each instant on its own (SystemAssembler.load, paper (11)) and the stresses of
    # the strains of all instants at once (paper (14)-(15)): the blocks of instants that keep
    # a long path's temporaries small must give the same numbers
    from elastokin.solve.stress import equivalent_stress, stress_history

    _, asm = reference_assembler(list(overrides), 30)
    by_instant = np.array([asm.load(k) for k in range(31)])
    np.testing.assert_allclose(asm.loads(block=7), by_instant, rtol=1e-13,
                               atol=1e-13 * np.abs(by_instant).max())
    np.testing.assert_array_equal(asm.loads(block=7), asm.loads())
    q = np.random.default_rng(5).normal(size=(31, asm.n_dof)) * 1e-5
    steps = np.arange(31)
    strains = asm.strains(q, steps)
    moduli = {"E": 2.1e11, "G": 8e10, "r": 0.02}
    sigma, least = stress_history(asm, q, steps, block=7, **moduli)
    np.testing.assert_array_equal(sigma, equivalent_stress(**strains, **moduli))
    np.testing.assert_array_equal(least, strains["axial_strain"].min(axis=-1))


@pytest.mark.parametrize("kind", ["hermite5", "hermite3"])
def test_node_scales_are_the_element_scale_factors_of_one_node(kind):
    # the definition: t_i = sqrt(m_f L) L^d(i), s_i = sqrt(k_f) L^(d(i) - p_f/2)
    # (elements.scale_factors), here evaluated per distinct power of L_e
    from elastokin.fe import elements
    from elastokin.fe.assembly import node_scales

    _, asm = reference_assembler([f"discretization.element={kind}"], 3)
    Le = np.random.default_rng(2).uniform(0.05, 0.4, size=(4, 5))
    t, s = node_scales(asm.link, Le)
    t_ref, s_ref = elements.scale_factors(kind, asm.link.props, Le)
    dpn = asm.link.dofs_per_node
    np.testing.assert_allclose(t, t_ref[..., :dpn], rtol=1e-14)
    np.testing.assert_allclose(s, s_ref[..., :dpn], rtol=1e-14)


def test_powers_by_products_and_square_roots_are_those_of_pow_to_a_few_ulp():
    # x^(k + 1/2) = x^k sqrt(x) and x^k by repeated squaring (elastokin.fe.structure_kernels)
    # against the general pow of the C library (numpy's power); any other exponent is pow itself
    from elastokin.fe.structure_kernels import monomials as fill

    def monomials(x, coefficient, exponents, of_column):
        out = np.empty((x.size, of_column.size))
        fill(x, coefficient, exponents, of_column, out)
        return out

    x = np.random.default_rng(5).uniform(0.01, 3.0, size=200)
    exponents = np.array([-3.0, -2.5, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 5.0, 7.5])
    coefficient = np.linspace(0.5, 2.0, exponents.size)
    got = monomials(x, coefficient, exponents, np.arange(exponents.size))
    expected = coefficient * x[:, None] ** exponents
    np.testing.assert_allclose(got, expected, rtol=8 * np.finfo(float).eps, atol=0)
    other = np.array([0.3, -1.25, 2.0 / 3.0])
    np.testing.assert_array_equal(monomials(x, np.ones(3), other, np.arange(3)),
                                  x[:, None] ** other)
    # a column may repeat a power (each distinct power is evaluated once)
    plain = monomials(x, np.ones(2), exponents[:2], np.arange(2))
    np.testing.assert_array_equal(monomials(x, np.ones(3), exponents[:2], np.array([1, 0, 1])),
                                  plain[:, [1, 0, 1]])
