"""Hostile input, class by class: whatever the command line is given, it either works or stops
with one clear line (``elastokin: error: <key>: …``) and exit status 2 — no traceback, no
silent nonsense, no file left behind, nothing already there changed.

Each row of :data:`CORPUS` is one input: the command line (``{ref}`` the reference case,
``{tmp}`` a scratch directory, ``{out}`` the output path), an optional file written first, and
a fragment the message must contain (the key, or what was wrong).
"""

from __future__ import annotations

import os
import stat
import time
from pathlib import Path

import pytest

from elastokin.cli import main

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"
REF_TEXT = REFERENCE.read_text()


def _nested(depth: int) -> str:
    return "a: " + "[" * depth + "]" * depth + "\n"


def _alias_bomb() -> str:
    lines = ['a0: &a0 ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    for k in range(1, 10):
        refs = ", ".join([f"*a{k - 1}"] * 9)
        lines.append(f"a{k}: &a{k} [{refs}]")
    return "\n".join(lines) + "\n"


def _run(*sets: str, cmd: str = "run") -> list[str]:
    out = ["{cmd}", "{ref}"] + (["-o", "{out}"] if cmd == "run" else [])
    for s in sets:
        out += ["--set", s]
    return [cmd if a == "{cmd}" else a for a in out]


# (name, argv, file to write first (name, text or bytes) or None, fragment of the message)
CORPUS = [
    # ---- 1. every number finite, every type exact ------------------------------------------
    ("mass nan", _run("platform.mass=.nan"), None, "platform.mass: expected a finite number"),
    ("mass inf", _run("platform.mass=.inf"), None, "platform.mass: expected a finite number"),
    ("duration nan", _run("trajectory.duration=.nan"), None, "trajectory.duration: expected a finite"),
    ("gravity nan", _run("gravity=[0, 0, .nan]"), None, "gravity.2: expected a finite number"),
    ("gravity -inf", _run("gravity=[-.inf, 0, 0]"), None, "gravity.0: expected a finite number"),
    ("radius nan", _run("section.radius=.nan"), None, "section.radius: expected a finite"),
    ("time step inf", _run("integration.time_step=.inf"), None, "integration.time_step: expected a finite"),
    ("beta nan", _run("integration.beta=.nan"), None, "integration.beta: expected a finite"),
    ("circle radius nan", _run("trajectory.circle.radius=.nan"), None, "trajectory.circle.radius: expected a finite"),
    ("base point nan", _run("mechanism.limbs.2.base_point=[.nan, 0, 0]"), None,
     "mechanism.limbs.2.base_point.0: expected a finite"),
    ("damping ratio nan", _run("damping.ratios=[.nan, 0.02]"), None, "damping.ratios.0: expected a finite"),
    ("cylinder length inf", _run("mechanism.cylinder_length=.inf"), None, "mechanism.cylinder_length: expected a finite"),
    ("inertia nan", _run("platform.inertia_per_mass=[[.nan,0,0],[0,1,0],[0,0,1]]"), None,
     "platform.inertia_per_mass.0.0: expected a finite"),
    ("n_modes float", _run("modal.n_modes=2.0"), None, "modal.n_modes: expected integer, got 2.0"),
    ("n_instants float", _run("modal.n_instants=3.0"), None, "modal.n_instants: expected integer, got 3.0"),
    ("elements float", _run("discretization.elements_per_link=4.0"), None,
     "discretization.elements_per_link: expected integer, got 4.0"),
    ("stations bool", _run("discretization.stations_per_element=true"), None,
     "discretization.stations_per_element: expected integer, got True"),
    ("mass bool", _run("platform.mass=true"), None, "platform.mass: expected number, got True"),
    ("radius string number", _run("section.radius='0.02'"), None, "section.radius: expected number, got '0.02'"),
    ("name control character", _run('name="ref\\u0007case"'), None, "name: expected a name"),
    ("limb name control character", _run('mechanism.limbs.0.name="1\\n2"'), None,
     "mechanism.limbs.0.name: expected a name"),
    ("duplicate key", ["run", "{tmp}/dup.yaml", "-o", "{out}"],
     ("dup.yaml", REF_TEXT + "\nsection:\n  radius: 0.03\n"), "duplicate key 'section'"),
    ("duplicate nested key", ["run", "{tmp}/dup2.yaml", "-o", "{out}"],
     ("dup2.yaml", REF_TEXT.replace("  radius: 0.020", "  radius: 0.020\n  radius: 0.03", 1)
      if "  radius: 0.020" in REF_TEXT else REF_TEXT + "\nx: 1\nx: 2\n"), "duplicate key"),
    # ---- 2. hostile files ------------------------------------------------------------------
    ("not utf-8", ["run", "{tmp}/latin1.yaml", "-o", "{out}"],
     ("latin1.yaml", "name: caf\xe9\n".encode("latin-1")), "is not UTF-8 text"),
    ("a directory", ["run", "{tmp}", "-o", "{out}"], None, "is a directory"),
    ("dev null", ["run", "/dev/null", "-o", "{out}"], None, "is not a regular file"),
    ("empty file", ["run", "{tmp}/empty.yaml", "-o", "{out}"], ("empty.yaml", ""),
     "expected a mapping of keys"),
    ("a list", ["run", "{tmp}/list.yaml", "-o", "{out}"], ("list.yaml", "- 1\n- 2\n"),
     "expected a mapping of keys, got a list"),
    ("deep nesting", ["run", "{tmp}/deep.yaml", "-o", "{out}"], ("deep.yaml", _nested(10000)),
     "nested deeper than"),
    ("alias bomb", ["run", "{tmp}/bomb.yaml", "-o", "{out}"], ("bomb.yaml", _alias_bomb()),
     "aliases"),
    ("one alias", ["run", "{tmp}/alias.yaml", "-o", "{out}"],
     ("alias.yaml", REF_TEXT + "\nextra: &x 1\nmore: *x\n"), "aliases"),
    ("huge file", ["run", "{tmp}/huge.yaml", "-o", "{out}"],
     ("huge.yaml", "# " + "x" * (2 << 20) + "\n"), "larger than"),
    ("binary file", ["run", "{tmp}/bin.yaml", "-o", "{out}"], ("bin.yaml", bytes(range(256))),
     "is not UTF-8 text"),
    ("missing file", ["run", "{tmp}/nope.yaml", "-o", "{out}"], None, "does not exist"),
    ("tabs in yaml", ["run", "{tmp}/tab.yaml", "-o", "{out}"], ("tab.yaml", "a:\n\tb: 1\n"),
     "is not valid YAML"),
    ("python tag", ["run", "{tmp}/tag.yaml", "-o", "{out}"],
     ("tag.yaml", "a: !!python/object/apply:os.system ['true']\n"), "is not valid YAML"),
    # ---- 3. resources before work ----------------------------------------------------------
    ("very long path", _run("trajectory.duration=1e5", "modal.n_instants=3"), None,
     "expected at most"),
    ("very fine mesh", _run("discretization.elements_per_link=512"), None, "estimated"),
    ("tiny step", _run("integration.time_step=1e-9"), None, "estimated"),
    # ---- 4. physical plausibility ----------------------------------------------------------
    ("radius in mm", _run("section.radius=20"), None, "section.radius: expected at most"),
    ("link too short", _run("mechanism.link_length=0.1"), None,
     "mechanism.link_length: expected at least"),
    ("poisson above one half", _run(
        "materials.custom.soft={density: 1000, youngs_modulus: 1e9, shear_modulus: 3e8, "
        "poisson_ratio: 0.7}", "materials.links=soft"), None,
     "materials.custom.soft.poisson_ratio"),
    ("poisson below minus one", _run(
        "materials.custom.odd={density: 1000, youngs_modulus: 1e9, shear_modulus: 3e8, "
        "poisson_ratio: -1.5}", "materials.links=odd"), None,
     "materials.custom.odd.poisson_ratio"),
    ("equal rayleigh frequencies", _run("damping.frequencies=[100, 100]"), None,
     "damping.frequencies: expected two increasing"),
    ("gamma below one half", _run("integration.gamma=0.3"), None, "integration.gamma"),
    ("beta below gamma/2", _run("integration.beta=0.2"), None, "integration.beta"),
    ("zero damping frequency", _run("damping.frequencies=[0, 100]"), None, "damping.frequencies"),
    ("negative damping ratio", _run("damping.ratios=[-0.02, 0.02]"), None, "damping.ratios.0"),
    ("zero gravity vector list", _run("gravity=[0, 0]"), None, "gravity"),
    ("modes zero", ["modes", "{ref}", "-n", "0"], None, "--n-modes: expected"),
    ("modes negative", ["modes", "{ref}", "-n", "-3"], None, "--n-modes: expected"),
    ("modes time negative", ["modes", "{ref}", "--time", "-1"], None, "--time: expected instants"),
    ("modes time nan", ["modes", "{ref}", "--time", "nan"], None, "--time: expected instants"),
    ("modes time beyond", ["modes", "{ref}", "--time", "1e9"], None, "--time: expected instants"),
    # ---- 5. numbers beyond double precision (valid one by one, overflowing together) --------
    ("mass at the largest float", _run("platform.mass=1e308"), None, "platform.mass: 1e+308"),
    ("mass overflowing the energies", _run("platform.mass=1e100"), None,
     "platform.mass: 1e+100 (the case's number of most extreme magnitude) makes its static"),
    ("gravity at the largest float", _run("gravity=[1e308, 0, -9.81]"), None, "gravity.0: 1e+308"),
    ("circle at 1e100 rad/s", _run("trajectory.circle.angular_rate=1e100"), None,
     "trajectory.circle.angular_rate: 1e+100"),
    ("inertia at 1e300", _run("platform.inertia_per_mass=[[1e300,0,0],[0,1e300,0],[0,0,1e300]]"),
     None, "makes its mass matrix"),
    ("links of density 1e300", _run(
        "materials.custom.dense={density: 1e300, youngs_modulus: 2e11, shear_modulus: 8e10, "
        "poisson_ratio: 0.25}", "materials.links=dense"), None,
     "materials.custom.dense.density: 1e+300"),
    ("links of modulus 1e-300", _run(
        "materials.custom.soft={density: 7800, youngs_modulus: 1e-300, shear_modulus: 4e-290, "
        "poisson_ratio: 0.25}", "materials.links=soft"), None,
     "materials.custom.soft.youngs_modulus: 1e-300"),
    ("modes of a mass at the largest float", ["modes", "{ref}", "--set", "platform.mass=1e308"],
     None, "platform.mass: 1e+308"),
    # ---- 6. the output path, checked before the solve ---------------------------------------
    ("output is a directory", ["run", "{ref}", "-o", "{tmp}"], None, "-o: "),
    ("output parent missing", ["run", "{ref}", "-o", "{tmp}/no/such/dir/x.nc"], None,
     "-o: the folder"),
    ("output under a file", ["run", "{ref}", "-o", "{tmp}/file.txt/x.nc"], ("file.txt", "x"),
     "-o: "),
    ("output is the input", ["run", "{tmp}/case.yaml", "-o", "{tmp}/case.yaml"],
     ("case.yaml", REF_TEXT), "is the configuration file itself"),
    ("output a device", ["run", "{ref}", "-o", "/dev/full"], None, "-o: "),
    ("output empty", ["run", "{ref}", "-o", ""], None, "-o: expected a file path"),
    ("output a fifo", ["run", "{ref}", "-o", "{tmp}/fifo.nc"], "FIFO", "-o: "),
    ("output in proc", ["run", "{ref}", "-o", "/proc/elastokin-case.nc"], None, "-o: "),
    ("modes output parent missing", ["modes", "{ref}", "-o", "{tmp}/no/such/dir/x.nc"], None,
     "-o: the folder"),
    ("modes vtk is a directory", ["modes", "{ref}", "--vtk", "{tmp}"], None, "--vtk: "),
    ("modes vtk suffix", ["modes", "{ref}", "--vtk", "{tmp}/out/mesh.txt"], None,
     "--vtk: expected a .vtu or .vtk file"),
    ("modes vtk two instants", ["modes", "{ref}", "--time", "0", "0.5", "--vtk",
                                "{tmp}/out/mesh.vtu"], None, "--vtk: expected one --time instant"),
    # ---- overrides -------------------------------------------------------------------------
    ("override without key", _run("=3"), None, "--set: expected dotted.key=value"),
    ("override bad yaml", _run("platform.mass=[1,"), None, "--set platform.mass: value"),
    ("override under a number", _run("platform.mass.x=3"), None, "platform.mass is not a mapping"),
    ("override list index word", _run("mechanism.limbs.first.name=a"), None, "list index"),
    ("override huge list", _run("gravity=[" + ", ".join(["1"] * 5000) + "]"), None,
     "gravity: expected a list of at most 3 items"),
]


def _prepare(tmp: Path, entry) -> tuple[list[str], Path]:
    _name, argv, written, _fragment = entry
    out = tmp / "out" / "case.nc"
    out.parent.mkdir()
    if written == "FIFO":
        os.mkfifo(tmp / "fifo.nc")
    elif written is not None:
        fname, text = written
        (tmp / fname).write_bytes(text if isinstance(text, bytes) else text.encode())
    args = [a.replace("{ref}", str(REFERENCE)).replace("{tmp}", str(tmp))
            .replace("{out}", str(out)) for a in argv]
    return args, out


def _snapshot(tmp: Path) -> dict:
    """Every path under ``tmp``, with the size and modification time of the regular files (a
    folder's own time changes when a file is tried and removed in it; that is no change)."""
    out = {}
    for p in tmp.rglob("*"):
        mode = p.stat().st_mode
        out[p] = (p.stat().st_mtime_ns, p.stat().st_size) if stat.S_ISREG(mode) else None
    return out


@pytest.mark.parametrize("entry", CORPUS, ids=[e[0] for e in CORPUS])
def test_hostile_input_stops_with_one_clear_line(entry, tmp_path, capsys):
    _name, _, _, fragment = entry
    args, out = _prepare(tmp_path, entry)
    before = _snapshot(tmp_path)
    start = time.perf_counter()
    status = main(args)           # any exception other than the exit status is a failure
    elapsed = time.perf_counter() - start
    err = capsys.readouterr().err.strip()
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert status == 2, f"exit status {status}, stderr: {err[:300]!r}"
    assert lines and lines[-1].startswith("elastokin: error: "), err[:300]
    assert len(lines) <= 2 and all(len(ln) < 400 for ln in lines), err[:600]
    assert fragment in lines[-1], lines[-1]
    assert elapsed < 5, f"{elapsed:.1f} s"          # refused up front, not after the work
    assert _snapshot(tmp_path) == before, "a file was left or changed"
    assert not out.exists() and not any(out.parent.iterdir())


def test_the_corpus_is_large_enough():
    assert len(CORPUS) >= 60


def test_a_material_whose_moduli_disagree_warns_and_runs(tmp_path, capsys):
    # the paper's steel: G = 70 GPa, but E / 2(1 + ν) = 206 / 2.56 = 80.5 GPa
    out = tmp_path / "case.nc"
    status = main(["run", str(REFERENCE), "-o", str(out), "--set", "trajectory.duration=0.004",
                   "--set", "modal.n_instants=2"])
    err = capsys.readouterr().err
    assert status == 0 and out.is_file()
    assert "elastokin: warning: materials.links: 'steel' has G = 70 GPa, but E / 2(1 + ν) = " \
           "80.47 GPa (-13%)" in err


def test_stale_temporary_files_of_a_killed_write_are_removed(tmp_path):
    from elastokin.io.atomic import atomic_write

    target = tmp_path / "case.nc"
    stale = tmp_path / ".case.k3j_x9zq.nc"          # what a kill during a write leaves
    stale.write_bytes(b"")
    other = tmp_path / ".other.k3j_x9zq.nc"          # another file's: not ours to remove
    other.write_bytes(b"")
    atomic_write(target, lambda tmp: Path(tmp).write_text("x"))
    assert target.read_text() == "x" and not stale.exists() and other.exists()
