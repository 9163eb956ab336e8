"""The package's import graph, read from its source with :mod:`ast` (nothing is imported).

Every ``import`` and ``from … import`` of a module of this package counts, at module level or
inside a function, so that a dependency cannot hide in a function body. The graph serves two
purposes: the test that the package has no import cycle and that its layers depend one way
(``tests/test_architecture.py``), and the source digests of :mod:`elastokin.provenance`.

>>> graph = import_graph()                                     # doctest: +SKIP
>>> sorted(graph["elastokin.solve.modal"])                     # doctest: +SKIP
['elastokin.errors', 'elastokin.fe.arrow']
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = "elastokin"
ROOT = Path(__file__).resolve().parent
"""The package's source folder."""


def module_name(path: Path, root: Path = ROOT) -> str:
    """``elastokin.fe.arrow`` for ``<root>/fe/arrow.py``; a package is its ``__init__``."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join([PACKAGE, *parts])


def modules(root: Path = ROOT) -> dict[str, Path]:
    """Every module of the package: ``{dotted name: source file}``."""
    return {module_name(p, root): p for p in sorted(root.rglob("*.py"))
            if "__pycache__" not in p.parts}


def _is_package(name: str, known: dict[str, Path]) -> bool:
    return known[name].name == "__init__.py"


def _resolve(node: ast.ImportFrom, importer: str, known: dict[str, Path]) -> list[str]:
    """The package's modules that ``from … import …`` in module ``importer`` reaches."""
    if node.level:
        base = importer.split(".")
        if not _is_package(importer, known):
            base = base[:-1]
        base = base[:len(base) - (node.level - 1)]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    if target != PACKAGE and not target.startswith(PACKAGE + "."):
        return []
    found = []
    for alias in node.names:
        sub = f"{target}.{alias.name}"
        found.append(sub if sub in known else target)
    return found


#: The fields of the AST nodes that hold statements: an import is a statement, and a statement
#: is only ever in one of these lists (of a module, a def or class, a compound statement, an
#: except clause or a match case).
_STATEMENT_LISTS = ("body", "orelse", "finalbody", "handlers", "cases")


def statements(tree: ast.AST):
    """Every statement of ``tree``, at any depth, without visiting its expressions (a tenth
    of the nodes: ``ast.walk`` over the package took 0.12 s, this 0.01 s)."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        for field in _STATEMENT_LISTS:
            todo.extend(getattr(node, field, None) or ())


def imports_of(name: str, known: dict[str, Path] | None = None) -> set[str]:
    """The package's modules that module ``name`` imports (directly), anywhere in its body."""
    known = modules() if known is None else known
    tree = ast.parse(known[name].read_text(encoding="utf-8"), filename=str(known[name]))
    found: set[str] = set()
    for node in statements(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names
                      if a.name == PACKAGE or a.name.startswith(PACKAGE + ".")}
        elif isinstance(node, ast.ImportFrom):
            found |= set(_resolve(node, name, known))
    # importing a.b.c runs the packages a and a.b first: they are dependencies too
    for target in list(found):
        parts = target.split(".")
        found |= {".".join(parts[:k]) for k in range(1, len(parts))}
    found.discard(name)
    return {m for m in found if m in known}


def import_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """``{module: the package's modules it imports}`` for every module of the package."""
    known = modules(root)
    return {name: imports_of(name, known) for name in known}


def closure(start, graph: dict[str, set[str]]) -> set[str]:
    """The modules ``start`` (names) and everything they import, transitively."""
    seen, todo = set(), list(start)
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo.extend(graph.get(name, ()))
    return seen


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle ``[a, b, …, a]``, or None when the graph is acyclic (depth-first)."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(name: str) -> list[str] | None:
        state[name] = 1
        path.append(name)
        for dep in sorted(graph.get(name, ())):
            if state.get(dep) == 1:
                return path[path.index(dep):] + [dep]
            if dep not in state:
                cycle = visit(dep)
                if cycle:
                    return cycle
        path.pop()
        state[name] = 2
        return None

    for name in sorted(graph):
        if name not in state:
            cycle = visit(name)
            if cycle:
                return cycle
    return None
