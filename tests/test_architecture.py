"""The package's shape, read from its source with ``ast``: the rules of the design card.

- no import cycle between the package's modules (counting every import, lazy ones too);
- no private name (``_name``) imported from another module of the package;
- no function longer than ``MAX_FUNCTION_LINES`` lines;
- Taichi kernels only in ``kernels/``, rerun only in ``viz/``.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Source folder of each installed package name (setuptools package-dir in pyproject.toml).
PACKAGE_DIRS = {"tcontact": ROOT / "tcontact", "tcontact.kernels": ROOT / "kernels", "tcontact.viz": ROOT / "viz"}
#: "Functions under ~80 lines" (the design card); docstrings count.
MAX_FUNCTION_LINES = 80


def _modules() -> dict[str, Path]:
    found = {}
    for package, folder in PACKAGE_DIRS.items():
        for path in sorted(folder.rglob("*.py")):
            rel = path.relative_to(folder).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            name = ".".join([package, *parts])
            if name.startswith("tcontact.kernels") and package == "tcontact":
                continue
            found[name] = path
    return found


MODULES = _modules()


def _is_package(name: str) -> bool:
    return MODULES[name].name == "__init__.py"


def _resolve(module: str, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module if _is_package(module) else module.rsplit(".", 1)[0]
    for _ in range(node.level - 1):
        base = base.rsplit(".", 1)[0]
    return f"{base}.{node.module}" if node.module else base


def _imports(module: str) -> list[tuple[str, str | None, int]]:
    """(imported module, imported name or None, line) for every import in ``module``."""
    tree = ast.parse(MODULES[module].read_text())
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(alias.name, None, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(module, node)
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                out.append((sub, None, node.lineno) if sub in MODULES else (target, alias.name, node.lineno))
    return out


def _graph() -> dict[str, set[str]]:
    graph = {}
    for module in MODULES:
        deps = set()
        for target, _, _ in _imports(module):
            # Importing a.b.c runs a and a.b first; only edges inside the package count.
            while target and target not in MODULES:
                target = target.rsplit(".", 1)[0] if "." in target else ""
            if target and target != module and not module.startswith(target + "."):
                deps.add(target)
        graph[module] = deps
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_walker_sees_the_package():
    assert {"tcontact", "tcontact.cli", "tcontact.normal.grid", "tcontact.kernels.projection", "tcontact.viz"} <= set(
        MODULES
    )
    assert "tcontact.halfspace.convolution" in _graph()["tcontact.normal.grid"]


def test_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycles():
    assert _cycles(_graph()) == []


def test_no_private_names_imported_across_modules():
    offenders = [
        f"{module}:{line} imports {name} from {target}"
        for module in MODULES
        for target, name, line in _imports(module)
        if name and name.startswith("_") and not name.startswith("__") and target.startswith("tcontact")
    ]
    assert offenders == []


def _long_functions() -> list[str]:
    out = []
    for module, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    out.append(f"{module}.{node.name} ({length} lines, {path.name}:{node.lineno})")
    return out


def test_no_function_longer_than_the_limit():
    assert _long_functions() == []


@pytest.mark.parametrize(
    "library, home",
    [("taichi", "tcontact.kernels"), ("rerun", "tcontact.viz")],
)
def test_libraries_stay_in_their_folder(library, home):
    offenders = []
    for module in MODULES:
        if module.startswith(home) or (library == "taichi" and module == "tcontact.backend"):
            continue
        for target, _, line in _imports(module):
            if target == library or target.startswith(library + "."):
                offenders.append(f"{module}:{line}")
    assert offenders == []
