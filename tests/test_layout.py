"""The package layout: no import cycle, layers that import only downwards, Exudyn behind one adapter.

The imports are read from the source with ``ast`` (every ``import`` statement,
also those inside functions), so a lazy import counts like any other.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("exu_synchro", "cam_fem")
#: exu_synchro's layers, lowest first: a module may import from its own layer and the ones before it
LAYERS = (
    "lazy",
    "units",
    "physics",
    "cases",
    "models",
    "solvers",
    "report",
    "results",
    "simulation",
    "gear_change",
    "reference",
    "comparison",
    "studies",
    "cli",
)
#: the only package whose modules may import exudyn
EXUDYN_ADAPTER = "exu_synchro.solvers.exudyn_adapter"
MAX_LINES = 600


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules():
    return {_module_name(path): path for package in PACKAGES for path in sorted((ROOT / package).rglob("*.py"))}


def _imports(name: str, path: Path):
    """Absolute names of the modules (and module attributes) a module imports."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module
            found.append(stem)
            found += [f"{stem}.{alias.name}" for alias in node.names]
    return found


def _graph():
    """module -> set of project modules it imports (``from . import x`` resolves to module ``x``)."""
    modules = _modules()
    graph = {}
    for name, path in modules.items():
        # a package is initialised before any of its modules anyway: an edge to an ancestor says nothing
        ancestors = {".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)}
        graph[name] = {
            target
            for target in _imports(name, path)
            if target in modules and target != name and target not in ancestors
        }
    return graph


def _layer(name: str) -> int:
    parts = name.split(".")
    if parts[0] != "exu_synchro" or len(parts) == 1:
        return len(LAYERS)  # the package itself re-exports from every layer
    return LAYERS.index(parts[1])


def test_there_is_no_import_cycle():
    graph = _graph()
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(node):  # Tarjan's strongly connected components
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for target in graph[node]:
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in on_stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for node in graph:
        if node not in index:
            visit(node)
    assert not cycles, f"import cycles: {cycles}"


def test_layers_import_only_downwards():
    upward = [
        f"{name} -> {target}"
        for name, targets in _graph().items()
        if name.startswith("exu_synchro.")
        for target in targets
        if target.startswith("exu_synchro") and target != "exu_synchro" and _layer(target) > _layer(name)
    ]
    assert not upward, "imports from a higher layer:\n" + "\n".join(sorted(upward))


def test_no_module_imports_the_package_root():
    """A module inside exu_synchro importing ``exu_synchro`` itself would pull in every layer."""
    offenders = [
        name for name, targets in _graph().items() if name.startswith("exu_synchro.") and "exu_synchro" in targets
    ]
    assert not offenders, offenders


def test_only_the_adapter_imports_exudyn():
    offenders = [
        name
        for name, path in _modules().items()
        if name != EXUDYN_ADAPTER
        and not name.startswith(EXUDYN_ADAPTER + ".")
        and any(target == "exudyn" or target.startswith("exudyn.") for target in _imports(name, path))
    ]
    assert not offenders, f"modules importing exudyn outside {EXUDYN_ADAPTER}: {offenders}"


def test_cam_fem_does_not_import_exu_synchro_or_exudyn():
    offenders = [
        name
        for name, path in _modules().items()
        if name.startswith("cam_fem")
        and any(target.split(".")[0] in ("exu_synchro", "exudyn") for target in _imports(name, path))
    ]
    assert not offenders, offenders


@pytest.mark.parametrize("package", PACKAGES)
def test_no_module_is_over_600_lines(package):
    long = [
        f"{path.relative_to(ROOT)} ({count} lines)"
        for path in sorted((ROOT / package).rglob("*.py"))
        for count in [len(path.read_text().splitlines())]
        if count > MAX_LINES
    ]
    assert not long, long


def test_every_layer_is_a_package_or_module_that_exists():
    for layer in LAYERS:
        assert (ROOT / "exu_synchro" / layer).is_dir() or (ROOT / "exu_synchro" / f"{layer}.py").is_file(), layer


def test_tests_mirror_the_packages():
    """Every exu_synchro sub-package and cam_fem has its folder of tests."""
    for layer in LAYERS:
        if (ROOT / "exu_synchro" / layer).is_dir():
            assert (ROOT / "tests" / "exu_synchro" / layer).is_dir(), layer
    assert (ROOT / "tests" / "cam_fem").is_dir()


def test_nothing_manipulates_sys_path():
    offenders = []
    for folder in ("exu_synchro", "cam_fem", "tests", "docs", "bench", "examples"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            if path.resolve() == Path(__file__).resolve():
                continue
            if "sys.path.insert" in path.read_text() or "sys.path.append" in path.read_text():
                offenders.append(str(path.relative_to(ROOT)))
    assert not offenders, offenders
