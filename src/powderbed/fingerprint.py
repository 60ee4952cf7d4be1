"""Which version of the science made a result.

Each rule's params carry the fingerprint of the package modules its script
runs (the modules it imports, and theirs, in turn), so that Snakemake re-runs
the jobs an edit of those modules affects and no other: a fixed formula in
`analysis/roughness.py` re-runs the analyses and what follows them, not a DEM
run. The fingerprint is of each module's syntax tree, so an edit of comments
or layout re-runs nothing.
"""

import ast
import hashlib
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


def _module_file(name: str) -> Path | None:
    """The file of module `name` (dotted, powderbed...), None if no module."""
    path = PACKAGE.parent.joinpath(*name.split("."))
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


@cache
def _tree(path: Path) -> ast.Module:
    """A module parsed once per process: the Snakefile fingerprints every
    rule's script, and their imports overlap."""
    return ast.parse(path.read_text(), filename=str(path))


@cache
def _syntax(path: Path) -> bytes:
    """The module's syntax tree as text: comments and layout left out."""
    return ast.dump(_tree(path)).encode()


def _statements(nodes: list) -> list[ast.stmt]:
    """Every statement in `nodes` and in the blocks nested in them (an import
    is a statement; not walking the expressions makes a module's walk several
    times faster)."""
    out = []
    for node in nodes:
        out.append(node)
        for block in ("body", "orelse", "finalbody", "handlers", "cases"):
            inner = getattr(node, block, [])
            if isinstance(inner, list):
                out += _statements(inner)
    return out


@cache
def _imported(path: Path) -> set[str]:
    """The powderbed modules a file imports, anywhere in it, with their
    packages (once per process: every rule's script walks the same modules)."""
    names = set()
    for node in _statements(_tree(path).body):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            # `from powderbed.x import y`: y may be a module or a name in x
            names |= {node.module, *(f"{node.module}.{a.name}" for a in node.names)}
    mine = {n for n in names if n == "powderbed" or n.startswith("powderbed.")}
    # importing powderbed.a.b runs powderbed/__init__.py and powderbed/a/__init__.py
    return {".".join(n.split(".")[: k + 1]) for n in mine for k in range(n.count(".") + 1)}


def modules_of(script: Path) -> list[Path]:
    """Every package module `script` runs, following imports."""
    seen: dict[str, Path] = {}
    todo = [Path(script)]
    while todo:
        for name in _imported(todo.pop()):
            path = _module_file(name)
            if path is not None and name not in seen:
                seen[name] = path
                todo.append(path)
    return sorted(set(seen.values()))


def fingerprint(script: Path | str) -> str:
    """A digest of the package code `script` runs."""
    digest = hashlib.sha256()
    for module in modules_of(Path(script)):
        digest.update(module.relative_to(PACKAGE).as_posix().encode())
        digest.update(_syntax(module))
    return digest.hexdigest()[:16]
