"""The package's shape: its layers import only downwards and never in a cycle, ``import bevplan``
leaves the plotting stack unloaded, and no submodule is hidden behind a function of its name."""

import ast
import importlib
import pkgutil
import subprocess
import sys
import types
from pathlib import Path

import pytest

import bevplan
from conftest import REPO

PACKAGE = REPO / "python" / "bevplan"

#: The layers, lowest first: a module may import its own layer's modules and those below.
LAYERS = (
    ("base", ("bevplan._core", "bevplan._checks", "bevplan.angles")),
    (
        "types",
        (
            "bevplan.config",
            "bevplan.goal",
            "bevplan.trajectory",
            "bevplan.metrics",
            "bevplan.result",
        ),
    ),
    ("processing", ("bevplan.processing",)),
    ("planner", ("bevplan.planner", "bevplan._interrupt", "bevplan.rolling")),
    ("maps", ("bevplan.maps",)),
    ("io", ("bevplan.io",)),
    ("scenarios", ("bevplan.scenarios",)),
    ("sim", ("bevplan.sim",)),
    ("tools", ("bevplan.tools",)),
)


def module_names() -> dict[str, Path]:
    """Every module of the source tree by dotted name (a package by its own name)."""
    names = {}
    for path in PACKAGE.rglob("*.py"):
        dotted = ".".join(("bevplan", *path.relative_to(PACKAGE).with_suffix("").parts))
        names[dotted.removesuffix(".__init__")] = path
    return names


def layer_of(module: str) -> int:
    for index, (_name, members) in enumerate(LAYERS):
        if any(module == m or module.startswith(m + ".") for m in members):
            return index
    raise AssertionError(f"{module} is in no layer: add it to LAYERS (and the design notes)")


def imports_of(module: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that ``module`` imports, at any depth of the file (inside
    functions and TYPE_CHECKING blocks too)."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            named = [f"{base}.{a.name}" for a in node.names if f"{base}.{a.name}" in known]
            targets = named if named and node.module is None else [base, *named]
        else:
            continue
        found.update(t for t in targets if t in known and t != module)
    return found


def graph() -> dict[str, set[str]]:
    modules = module_names()
    known = set(modules) | {"bevplan._core"}
    return {m: imports_of(m, p, known) for m, p in modules.items()}


def test_every_import_runs_down_the_layers() -> None:
    upward = []
    for module, targets in graph().items():
        if module == "bevplan":  # the public face gathers the layers
            continue
        upward += [f"{module} -> {t}" for t in targets if layer_of(t) > layer_of(module)]
    assert upward == []


def test_the_import_graph_has_no_cycle() -> None:
    g = graph()
    seen: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(module: str, path: list[str]) -> None:
        seen[module] = 1
        for target in sorted(g[module]):
            if seen.get(target) == 1:
                raise AssertionError(" -> ".join([*path, module, target]))
            if target not in seen and target in g:
                visit(target, [*path, module])
        seen[module] = 2

    for module in sorted(g):
        if module not in seen:
            visit(module, [])


def test_import_bevplan_leaves_the_plotting_stack_unloaded() -> None:
    code = (
        "import sys, bevplan\n"
        "print(sorted(m for m in ('matplotlib', 'PIL', 'tqdm') if m in sys.modules))\n"
        "bevplan.maps, bevplan.scenarios\n"
        "print('PIL' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["[]", "True"]


def test_no_submodule_is_shadowed_by_a_function() -> None:
    names = [m.name for m in pkgutil.walk_packages(bevplan.__path__, "bevplan.")]
    assert "bevplan.planner" in names and "bevplan.tools.cli" in names
    for name in names:
        module = importlib.import_module(name)
        assert isinstance(module, types.ModuleType), name
        parent, _, leaf = name.rpartition(".")
        assert isinstance(getattr(sys.modules[parent], leaf), types.ModuleType), name


@pytest.mark.parametrize("name", ["Planner", "plan", "Goal", "PlannerConfig", "Trajectory"])
def test_the_public_names_stay(name: str) -> None:
    assert name in bevplan.__all__ and hasattr(bevplan, name)
    assert callable(bevplan.maps.load) and callable(bevplan.scenarios.pocket)
