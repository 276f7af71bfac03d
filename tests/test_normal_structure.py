"""The normal-contact package's structure, read with ``ast``: no private name imported across
modules, no import cycle, no function over 80 lines, no import inside a function (a lazy
import hides a cycle), and a registry that lists every method module explicitly."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "tcontact"
NORMAL = sorted((ROOT / "normal").glob("*.py"))
CORE = [ROOT / "results.py", ROOT / "gaps.py"]
MAX_LINES = 80


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(path: Path) -> list[tuple[str, list[str], bool]]:
    """(absolute module, imported names, at module level) of every import in ``path``."""
    tree = ast.parse(path.read_text())
    package = _module_name(path).rsplit(".", 1)[0] if path.name != "__init__.py" else _module_name(path)
    top = set(map(id, tree.body))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = package.split(".")
            if node.level:
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            out.append((module, [a.name for a in node.names], id(node) in top))
        elif isinstance(node, ast.Import):
            out.extend((a.name, [], id(node) in top) for a in node.names)
    return out


@pytest.mark.parametrize("path", NORMAL + CORE, ids=lambda p: p.name)
def test_no_private_import_and_no_lazy_import(path):
    for module, names, at_top in _imports(path):
        if module.startswith("tcontact"):
            assert at_top, f"{path.name}: import of {module} inside a function"
            private = [n for n in names if n.startswith("_") and n != "__future__"]
            assert not private, f"{path.name} imports private {private} from {module}"


@pytest.mark.parametrize("path", NORMAL + CORE, ids=lambda p: p.name)
def test_functions_are_short(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            lines = node.end_lineno - node.lineno + 1
            assert lines <= MAX_LINES, f"{path.name}:{node.lineno} {node.name} has {lines} lines"


def _is_module(name: str) -> bool:
    path = ROOT.parent / name.replace(".", "/")
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def _targets(module: str, names: list[str]) -> set[str]:
    """The tcontact modules an import statement loads (``from pkg import mod`` loads pkg.mod)."""
    out = {module}
    out |= {f"{module}.{n}" for n in names if _is_module(f"{module}.{n}")}
    return out


def test_no_import_cycle_through_the_normal_package():
    """Depth-first search over the module-level imports of every tcontact module."""
    graph: dict[str, set[str]] = {}
    for path in ROOT.rglob("*.py"):
        edges = set()
        for module, names, at_top in _imports(path):
            if at_top and module.startswith("tcontact"):
                edges |= {t for t in _targets(module, names) if _is_module(t)}
        graph[_module_name(path)] = edges

    def visit(node, stack):
        if node in stack:
            return stack[stack.index(node):] + [node]
        for nxt in sorted(graph.get(node, ())):
            # A module importing its own package's __init__ is not a cycle worth reporting
            # here (the facade imports everything); parents are skipped.
            if nxt == node or node.startswith(nxt + "."):
                continue
            cycle = visit(nxt, stack + [node])
            if cycle:
                return cycle
        return None

    for name in sorted(n for n in graph if n.startswith("tcontact.normal") or n in ("tcontact.gaps", "tcontact.results")):
        cycle = visit(name, [])
        assert cycle is None, f"import cycle: {' -> '.join(cycle)}"


def test_registry_lists_every_method_explicitly():
    """METHODS is one literal dict in methods.py naming every method; no register() decorator."""
    from tcontact.normal.methods import METHODS

    tree = ast.parse((ROOT / "normal" / "methods.py").read_text())
    literal_keys = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            literal_keys |= {k.value for k in node.keys if isinstance(k, ast.Constant)}
    assert set(METHODS) == {"hertz", "hertz-table", "grid", "strip", "kp", "kpec"} == literal_keys
    for path in NORMAL:
        assert "register(" not in path.read_text(), path.name
        assert "ModuleNotFoundError" not in path.read_text(), path.name
