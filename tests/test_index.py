"""The package docstring's index of the paper: every entry resolves; the import graph of the
package has no cycle and no import of another module's private name, and follows the layers
that the docstring lists."""

import ast
import importlib
import re
from importlib import resources
from pathlib import Path

import pytest

import repro

PACKAGE = Path(repro.__file__).parent
ENTRY = re.compile(r"^\s{4}(\S.*?)\s{2,}(repro[\w.]*):(\S+)$")


def index_entries():
    doc = repro.__doc__.split("Paper index:")[1]
    return [m.groups() for line in doc.splitlines() if (m := ENTRY.match(line))]


def test_the_index_lists_the_paper():
    names = [name for name, _, _ in index_entries()]
    assert len(names) >= 35
    for wanted in ("Table 1", "Eq. 1", "Eq. 17", "Sec. 4.2.1", "Sec. 4.2.4", "Table 4"):
        assert wanted in names


@pytest.mark.parametrize("name,module,obj", index_entries())
def test_every_index_entry_resolves(name, module, obj):
    if obj.endswith(".toml"):
        assert (resources.files(module) / obj).is_file(), name
        return
    target = importlib.import_module(module)
    for part in obj.split("."):
        target = getattr(target, part)
    assert target is not None, name


def _imports(path: Path) -> list[tuple[str, list[str], bool]]:
    """(imported module, names, at top level) of each import from the package itself."""
    tree = ast.parse(path.read_text())
    mod = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    out = []
    top = set(map(id, tree.body))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package.split(".")
            base = base[: len(base) - node.level + 1]
            target = ".".join(base + ([node.module] if node.module else []))
            out.append((target, [a.name for a in node.names], id(node) in top))
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("repro"):
            out.append((node.module, [a.name for a in node.names], id(node) in top))
        elif isinstance(node, ast.Import):
            out += [(a.name, [], id(node) in top) for a in node.names if a.name.startswith("repro")]
    return out


def _module_of(name: str) -> str:
    path = PACKAGE.parent / Path(*name.split("."))
    return name if path.with_suffix(".py").is_file() or path.is_dir() else name.rsplit(".", 1)[0]


@pytest.mark.slow
def test_no_cycle_and_no_private_import():
    graph: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        mod = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        mod = mod.removesuffix(".__init__")
        deps = graph.setdefault(mod, set())
        for target, names, _ in _imports(path):
            for n in names:
                assert not n.startswith("_") or n == "__version__", f"{mod} imports {target}.{n}"
                full = f"{target}.{n}"
                deps.add(_module_of(full) if _module_of(full) != target else target)
    state: dict[str, int] = {}

    def visit(m: str, trail: list[str]) -> None:
        if state.get(m) == 2:
            return
        assert state.get(m) != 1, "import cycle: " + " -> ".join(trail + [m])
        state[m] = 1
        for d in sorted(graph.get(m, ())):
            if d != m and d in graph and not m.startswith(d + "."):
                visit(d, trail + [m])
        state[m] = 2

    for m in sorted(graph):
        visit(m, [])


@pytest.mark.slow
def test_imports_of_the_package_are_at_the_top_of_modules():
    late = [
        f"{path.relative_to(PACKAGE.parent)}: {target}"
        for path in sorted(PACKAGE.rglob("*.py"))
        for target, _, top in _imports(path)
        if not top
    ]
    assert late == []


def layers() -> list[set[str]]:
    """The layers of the package docstring, in order, each as the names it gives: a
    subpackage, or the top-level modules (``__init__`` for the package itself)."""
    text = repro.__doc__.split("in this list:", 1)[1]
    # a parenthesis keeps only the ``names`` it gives; the list ends at the first full stop
    flat = re.sub(r"\(([^()]*)\)", lambda m: " ".join(re.findall(r"``\w+``", m[1])), text)
    items = re.split(r",|\band\b", flat.split(".", 1)[0])
    return [set(names) for item in items if (names := re.findall(r"``(\w+)``", item))]


def _layer_name(module: str) -> str:
    """The subpackage a module is in, or the top-level module it is (``__init__`` for
    ``repro`` itself)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_the_layers_are_the_package():
    named = [name for layer in layers() for name in layer]
    assert len(named) == len(set(named)), named
    tree = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    tree |= {p.stem for p in PACKAGE.glob("*.py")}
    assert set(named) == tree
    assert layers()[0] == {"kernels"}, "kernels imports nothing of the package: it comes first"


@pytest.mark.slow
def test_every_import_goes_to_its_own_layer_or_one_above():
    rank = {name: i for i, layer in enumerate(layers()) for name in layer}
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        mod = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        mine = rank[_layer_name(mod.removesuffix(".__init__"))]
        for target, names, _ in _imports(path):
            for full in {_module_of(f"{target}.{n}") for n in names} or {target}:
                if rank[_layer_name(full)] > mine:
                    wrong.append(f"{mod} imports {full}")
    assert wrong == []


def test_planners_never_name_a_world_class():
    """The checker is the seam: planners ask it (and it asks the world's capabilities),
    never which world they were given."""
    named = [
        str(path.relative_to(PACKAGE))
        for path in sorted((PACKAGE / "planners").rglob("*.py"))
        if "AnalyticWorld" in path.read_text() or "BulletWorld" in path.read_text()
    ]
    assert named == []


def test_the_baseline_borrows_nothing_from_the_improved_planner():
    targets = [t for t, _, _ in _imports(PACKAGE / "planners" / "baseline.py")]
    assert targets and not [t for t in targets if t.startswith("repro.planners.improved")]
