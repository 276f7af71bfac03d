"""The normal-contact package's structure, read with ``ast``: no import inside a function (a
lazy import hides a cycle) and a registry that lists every method module explicitly. The
package-wide rules (cycles, private names, function length) are tests/test_architecture.py."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "tcontact"
NORMAL = sorted((ROOT / "normal").glob("*.py"))
CORE = [ROOT / "results.py", ROOT / "gaps.py"]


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
def test_no_lazy_import(path):
    """Stricter here than the package-wide rules of tests/test_architecture.py (cycles, private
    names, function length): the solvers import the project's modules at module level only."""
    for module, _, at_top in _imports(path):
        if module.startswith("tcontact"):
            assert at_top, f"{path.name}: import of {module} inside a function"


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
