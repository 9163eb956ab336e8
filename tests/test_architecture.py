"""The package's layout: no import cycle, dependencies one way down the layers, small modules,
light imports, and source digests that follow the folders.

The import graph is read from the source with :mod:`ast` (:mod:`elastokin.imports`), function
bodies included, so a cycle cannot hide behind a function-level import.
"""

import ast
import importlib
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from elastokin import imports, provenance

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = imports.ROOT

MAX_LINES = 500
"""No module longer than this (lines)."""

# The layers, bottom up: a module may import its own layer and those below, never above.
LAYERS = {
    "elastokin": 0, "elastokin._version": 0, "elastokin.errors": 0, "elastokin.quantities": 0,
    "elastokin.imports": 0, "elastokin.jit": 0,
    "elastokin.io": 1, "elastokin.provenance": 1,
    "elastokin.model": 2,
    "elastokin.fe": 3,
    "elastokin.solve": 4,
    "elastokin.study": 5, "elastokin.validation": 5,
    "elastokin.present": 6,
    "elastokin.pipeline": 7, "elastokin.cli": 7, "elastokin.__main__": 7,
}
# Beyond the order: siblings that must not know each other, and what the figures and the report
# must not reach (they read datasets and tables, never the solver's internals).
FORBIDDEN = {
    "elastokin.study": ("elastokin.validation", "elastokin.present", "elastokin.fe",
                        "elastokin.solve"),
    "elastokin.validation": ("elastokin.study", "elastokin.present"),
    "elastokin.present": ("elastokin.fe", "elastokin.solve", "elastokin.validation"),
    "elastokin.fe.elements": ("elastokin.fe.assembly", "elastokin.fe.system",
                              "elastokin.model"),
}


def _layer(module: str) -> str:
    """The longest key of LAYERS that ``module`` is (in)."""
    parts = module.split(".")
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in LAYERS:
            return ".".join(parts[:k])
    raise AssertionError(f"module {module!r} is in no layer of the architecture test")


def _within(module: str, prefix: str) -> bool:
    return module == prefix or module.startswith(prefix + ".")


@pytest.fixture(scope="module")
def graph():
    return imports.import_graph()


def test_the_package_has_no_import_cycle(graph):
    assert imports.find_cycle(graph) is None, " → ".join(imports.find_cycle(graph))


def test_dependencies_go_one_way_down_the_layers(graph):
    wrong = []
    for module, deps in graph.items():
        for dep in deps:
            if LAYERS[_layer(dep)] > LAYERS[_layer(module)]:
                wrong.append(f"{module} imports {dep} (a higher layer)")
            for scope, banned in FORBIDDEN.items():
                if _within(module, scope) and any(_within(dep, b) for b in banned):
                    wrong.append(f"{module} imports {dep}")
    assert not wrong, "\n".join(sorted(wrong))


def test_every_module_is_short():
    long = {name: n for name, path in imports.modules().items()
            if (n := len(path.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


# ---- the cycle finder itself: it must see what it is there to forbid -------------------------

def test_cycle_finder_reports_a_cycle_and_accepts_a_tree():
    assert imports.find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None
    assert imports.find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert imports.find_cycle({"a": {"a"}}) == ["a", "a"]


def _package(tmp_path, files: dict[str, str]) -> Path:
    root = tmp_path / "elastokin"
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return root


def test_a_cycle_through_a_function_level_import_is_found(tmp_path):
    # the shape the study, plotting and report modules once had: one import at module level,
    # the other inside a function
    root = _package(tmp_path, {
        "__init__.py": "",
        "study/__init__.py": "",
        "study/spec.py": "def run():\n    from ..present import figures\n",
        "present/__init__.py": "",
        "present/figures.py": "from ..study.spec import run\n",
    })
    cycle = imports.find_cycle(imports.import_graph(root))
    assert cycle is not None
    assert {"elastokin.study.spec", "elastokin.present.figures"} <= set(cycle)


def test_relative_absolute_and_package_imports_resolve(tmp_path):
    root = _package(tmp_path, {
        "__init__.py": "from ._version import v\n",
        "_version.py": "v = 1\n",
        "fe/__init__.py": "",
        "fe/arrow.py": "import numpy\nfrom . import kernels\n",
        "fe/kernels.py": "from elastokin.errors import E\n",
        "errors.py": "E = 1\n",
    })
    graph = imports.import_graph(root)
    assert graph["elastokin.fe.arrow"] == {"elastokin", "elastokin.fe", "elastokin.fe.kernels"}
    assert graph["elastokin.fe.kernels"] == {"elastokin", "elastokin.errors"}
    assert graph["elastokin"] == {"elastokin._version"}


def test_an_import_at_any_depth_is_found(tmp_path):
    # an import can sit in any statement list: a def in a class, if/else, for/else, while,
    # with, try/except/else/finally, a match case
    root = _package(tmp_path, {
        "__init__.py": "",
        **{f"m{k}.py": "" for k in range(10)},
        "deep.py": """
            class A:
                def f(self):
                    if x:
                        from . import m0
                    else:
                        from . import m1
            for i in y:
                pass
            else:
                from . import m2
            while z:
                from . import m3
            with w:
                try:
                    from . import m4
                except E:
                    from . import m5
                else:
                    from . import m6
                finally:
                    from . import m7
            match v:
                case 1:
                    from . import m8
            async def g():
                async with u:
                    import elastokin.m9
            """,
    })
    assert imports.import_graph(root)["elastokin.deep"] == (
        {"elastokin"} | {f"elastokin.m{k}" for k in range(10)})


def test_the_statement_walk_finds_the_imports_that_a_walk_of_every_node_finds():
    # the package's own modules: ast.walk visits every node, expressions included
    for path in imports.modules().values():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        every = [n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]
        found = [n for n in imports.statements(tree)
                 if isinstance(n, (ast.Import, ast.ImportFrom))]
        assert set(map(id, found)) == set(map(id, every)), path


# ---- what an import loads ------------------------------------------------------------------

def _loaded_after(statement: str) -> list[str]:
    code = (f"import sys; {statement}; "
            "print('\\n'.join(sorted(m for m in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout.split()


def test_import_elastokin_loads_no_numerical_library():
    loaded = _loaded_after("import elastokin")
    assert not [m for m in loaded if m.split(".")[0] in ("numpy", "scipy", "xarray", "numba")]
    assert not [m for m in loaded if m.startswith("elastokin.") and m not in
                ("elastokin._version", "elastokin.errors")]


def test_the_figures_load_no_model_and_no_solver():
    loaded = _loaded_after("import elastokin.present.figures, elastokin.present.validation_figures, "
                           "elastokin.present.robot, elastokin.present.vtk")
    solver = [m for m in loaded if m.startswith(("elastokin.model", "elastokin.fe",
                                                 "elastokin.solve", "elastokin.validation"))]
    assert not solver


def test_the_solver_loads_neither_study_nor_figures_nor_opensees():
    loaded = _loaded_after("import elastokin.solve.run")
    assert not [m for m in loaded if m.startswith(("elastokin.study", "elastokin.present",
                                                   "elastokin.validation", "openseespy",
                                                   "matplotlib"))]


def test_the_workflow_scripts_import_the_installed_package_only():
    for script in (ROOT / "workflow" / "scripts").glob("*.py"):
        text = script.read_text()
        assert "sys.path" not in text, script
        assert "from validation" not in text and "import validation" not in text, script


# ---- source digests follow the folders -------------------------------------------------------

@pytest.fixture()
def package_copy(tmp_path):
    root = tmp_path / "elastokin"
    shutil.copytree(PACKAGE, root, ignore=shutil.ignore_patterns("__pycache__"))
    return root


def _digests(root):
    return provenance.source_digests(root=root)


@pytest.mark.parametrize("edited, changed", [
    ("present/figures.py", {"plotting"}),
    ("present/report/templates/report.html.j2", {"report"}),
    ("present/report/tables.py", {"report"}),
    ("study/paper.py", {"study"}),
    ("study/reasons.py", {"study"}),
    ("validation/crosscheck.py", {"validation"}),
    ("solve/newmark.py", {"solver", "validation"}),
    ("fe/elements.py", {"solver", "validation"}),
    ("model/data/materials.yaml", {"solver", "study", "report", "validation"}),
    ("quantities.py", {"solver", "study", "plotting", "report", "validation"}),
])
def test_a_change_reruns_only_the_stages_that_depend_on_it(package_copy, edited, changed):
    before = _digests(package_copy)
    path = package_copy / edited
    path.write_text(path.read_text() + "\n# edited\n")
    after = _digests(package_copy)
    assert {part for part in before if before[part] != after[part]} == changed


def test_the_digests_of_the_stages_differ_and_are_stable():
    digests = _digests(PACKAGE)
    assert len(set(digests.values())) == len(digests)
    assert digests == _digests(PACKAGE)
    # all stages from one import graph, or one stage alone: the same digest
    assert provenance.source_digest("plotting", PACKAGE) == digests["plotting"]


def test_the_kept_import_graph_is_the_graph_and_follows_every_change(tmp_path, monkeypatch):
    root = _package(tmp_path, {"__init__.py": "", "a.py": "from . import b\n", "b.py": ""})
    cache = root / "__pycache__" / provenance.GRAPH_CACHE
    assert provenance.kept_import_graph(root) == imports.import_graph(root)
    assert cache.is_file()
    # unchanged source: the graph comes from the cache, no module is read again
    real = imports.imports_of
    monkeypatch.setattr(imports, "imports_of", lambda *a: pytest.fail("read again"))
    assert provenance.kept_import_graph(root)["elastokin.a"] == {"elastokin", "elastokin.b"}
    monkeypatch.setattr(imports, "imports_of", real)
    # a changed, an added module: read again
    (root / "a.py").write_text("")
    assert provenance.kept_import_graph(root)["elastokin.a"] == set()
    (root / "c.py").write_text("from .b import x\n")
    assert provenance.kept_import_graph(root)["elastokin.c"] == {"elastokin", "elastokin.b"}
    # a damaged cache is no cache
    cache.write_text("{not json")
    assert provenance.kept_import_graph(root) == imports.import_graph(root)
    # the package's own: its digests read the same graph as the uncached one
    assert provenance.kept_import_graph() == imports.import_graph()


# ---- every reference points to something that ships ----------------------------------------

_DOTTED = re.compile(r"\belastokin(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
_PATH = re.compile(r"\b(?:docs|config|tests|workflow|benchmarks|profiles)/[\w./-]*\w\.(?:md|py|yaml|smk|rst)\b")


def _documents():
    yield from (ROOT / name for name in ("README.md", "Snakefile"))
    yield from (ROOT / "config").glob("*.md")
    yield from (ROOT / "docs").glob("*.md")
    yield from (ROOT / "workflow").rglob("*.smk")
    yield from (p for p in PACKAGE.rglob("*") if p.suffix in (".py", ".j2", ".yaml")
                and "__pycache__" not in p.parts)
    yield from (ROOT / "config").glob("*.yaml")


def _resolves(ref: str) -> bool:
    parts = ref.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        try:
            for name in parts[k:]:
                obj = getattr(obj, name)
        except AttributeError:
            return False
        return True
    return False


def test_every_reference_to_code_or_a_file_points_to_something_that_ships():
    broken = []
    for doc in _documents():
        text = doc.read_text(encoding="utf-8")
        broken += [f"{doc.relative_to(ROOT)}: {ref}" for ref in set(_DOTTED.findall(text))
                   if not _resolves(ref.rstrip("."))]
        broken += [f"{doc.relative_to(ROOT)}: {path}" for path in set(_PATH.findall(text))
                   if not (ROOT / path).exists()]
    assert not broken, "\n".join(sorted(broken))
