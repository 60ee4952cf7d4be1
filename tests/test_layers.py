"""The package imports downward only: grains <- dem <- spreaders <- analysis
<- figures, with the config-level modules on top; and nothing below the top
reaches for a file outside the package."""

import ast
from pathlib import Path

from powderbed.fingerprint import PACKAGE

# a module may import its own package and the ones below it
LAYERS = ["grains", "dem", "spreaders", "analysis", "figures"]
TOP = len(LAYERS)


def _layer(module: str) -> int:
    """The layer of `powderbed.x...` (the modules beside the packages: the top)."""
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else TOP


def _imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return {n for n in names if n.startswith("powderbed.")}


def test_packages_import_downward_only():
    upward = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = "powderbed." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts)
        for imported in _imports(path):
            if _layer(imported) > _layer(module):
                upward.append(f"{module} imports {imported}")
    assert upward == []


def test_the_layering_check_sees_an_upward_import():
    assert _layer("powderbed.dem.spreading") < _layer("powderbed.spreaders.blade")
    assert _layer("powderbed.figures.tradeoff") < _layer("powderbed.tradeoff")


def test_no_module_below_the_top_reads_files_outside_the_package():
    outside = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.parent != PACKAGE and "parents[" in path.read_text():
            outside.append(str(path.relative_to(PACKAGE)))
    assert outside == []
