"""Which version of the science made a result.

Each rule's params carry the fingerprint of the package modules its script
runs (the modules it imports, and theirs, in turn), so that Snakemake re-runs
the jobs an edit of those modules affects and no other: a fixed formula in
`analysis/roughness.py` re-runs the analyses and what follows them, not a DEM
run. The fingerprint is of each module's syntax tree, so an edit of comments
or layout re-runs nothing.
"""

import ast
import atexit
import hashlib
import json
import os
import sys
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
# What the parses give (a module's imports, a script's fingerprint), kept on
# disk by the content they were parsed from and this Python's version (its
# syntax trees are another's): a Snakemake start fingerprints ~30 scripts
# over ~60 modules, and parsing them was ~0.5 s of every start. Keyed by
# content, an entry is never stale; without a writable cache each start parses.
CACHE = (
    Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    / "powderbed"
    / f"fingerprints-py{sys.version_info[0]}.{sys.version_info[1]}.json"
)
CACHE_SIZE = 4000  # entries kept, the newest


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
def _content(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@cache
def _stored() -> dict:
    """The cache as this process found it, with what it has added since."""
    try:
        stored = json.loads(CACHE.read_text())
    except (OSError, ValueError):
        return {}
    return stored if isinstance(stored, dict) else {}


_added: dict = {}


def _remember(key: str, value) -> None:
    if not _added:
        atexit.register(save_cache)
    _stored()[key] = _added[key] = value


def save_cache() -> None:
    """Write what this process added over what the cache holds now (another
    process may have written since), keeping the newest CACHE_SIZE entries."""
    if not _added:
        return
    try:
        on_disk = json.loads(CACHE.read_text())
    except (OSError, ValueError):
        on_disk = {}
    merged = {**(on_disk if isinstance(on_disk, dict) else {}), **_added}
    kept = dict(list(merged.items())[-CACHE_SIZE:])
    try:
        CACHE.parent.mkdir(parents=True, exist_ok=True)
        partial = CACHE.with_name(f"{CACHE.name}.{os.getpid()}.tmp")
        partial.write_text(json.dumps(kept))
        partial.replace(CACHE)  # whole or not at all, for the processes beside this one
    except OSError:
        pass
    _added.clear()


@cache
def _imported(path: Path) -> set[str]:
    """The powderbed modules a file imports, anywhere in it, with their
    packages (once per process: every rule's script walks the same modules)."""
    key = f"imports {_content(path)}"
    names = _stored().get(key)
    if not (isinstance(names, list) and all(isinstance(n, str) for n in names)):
        names = sorted(_parsed_imports(path))
        _remember(key, names)
    return set(names)


def _parsed_imports(path: Path) -> set[str]:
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
    modules = [(m, m.relative_to(PACKAGE).as_posix()) for m in modules_of(Path(script))]
    contents = "".join(f"{name} {_content(m)}\n" for m, name in modules)
    key = f"fingerprint {hashlib.sha256(contents.encode()).hexdigest()}"
    value = _stored().get(key)
    if not (isinstance(value, str) and len(value) == 16):
        digest = hashlib.sha256()
        for module, name in modules:
            digest.update(name.encode())
            digest.update(_syntax(module))
        value = digest.hexdigest()[:16]
        _remember(key, value)
    return value
