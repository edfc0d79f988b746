"""The package's import graph: no cycles, layers in one direction, no private names across packages.

Every ``import`` and ``from ... import`` in ``symsg/`` that runs, at module level or
inside a function (not those under ``if TYPE_CHECKING:``), is an edge from the importing module to the imported one (a name imported
from a package whose submodule it is counts as that submodule). Layering needs the
graph to be acyclic and every import to point down :data:`LAYERS`; a ``_private`` name
may be imported only within its own package (``symsg.symbolic`` from
``symsg.symbolic.*``, and so on).
"""

from __future__ import annotations

import ast
from pathlib import Path

import symsg

PACKAGE = Path(symsg.__file__).resolve().parent

#: the layers, lowest first: a package (or top-level module) imports only from layers
#: below its own. The explicit and symbolic engines share a layer and so never import
#: each other; the hybrid engine builds on both, the auto engine on all three.
LAYERS = [
    {"symsg.errors", "symsg.deps", "symsg.grammar"},
    {"symsg.resources", "symsg.progress", "symsg.limits"},
    {"symsg.frontend"},
    {"symsg.logic"},
    {"symsg.model"},
    {"symsg.dd"},
    {"symsg.explicit", "symsg.symbolic"},
    {"symsg.hybrid"},
    {"symsg.auto"},
    {"symsg.io", "symsg.simulate"},
    {"symsg.api", "symsg"},
    {"symsg.cli"},
    {"symsg.__main__"},
    {"symsg.examples"},         # installed copies of examples/: scripts that use the API
]


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _type_checking_only(tree: ast.AST) -> set[int]:
    """ids of the nodes under ``if TYPE_CHECKING:`` (annotations only, never run)."""
    out: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for child in node.body:
                out.update(id(n) for n in ast.walk(child))
    return out


def _edges(modules: dict[str, Path]):
    """(importer, imported module, imported name or None) for every import in symsg that
    runs (not those under ``if TYPE_CHECKING:``)."""
    for name, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        is_package = path.name == "__init__.py"
        skip = _type_checking_only(tree)
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.startswith("symsg"):
                        yield name, alias.name, None
            elif isinstance(node, ast.ImportFrom):
                target = _resolve(name, is_package, node)
                if not target.startswith("symsg"):
                    continue
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    if sub in modules:
                        yield name, sub, None
                    else:
                        yield name, target, alias.name


def _graph():
    modules = _modules()
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for src, dst, _ in _edges(modules):
        if dst in modules and dst != src:
            graph[src].add(dst)
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``graph`` (iterative depth-first search), or None."""
    state: dict[str, int] = {}
    for root in sorted(graph):
        if root in state:
            continue
        stack = [(root, iter(sorted(graph[root])))]
        path = [root]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                stack.pop()
                path.pop()
                state[node] = 2
            elif state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            elif nxt not in state:
                state[nxt] = 1
                path.append(nxt)
                stack.append((nxt, iter(sorted(graph[nxt]))))
    return None


def _package_of(module: str) -> str:
    """``symsg.symbolic`` for ``symsg.symbolic.iteration``; ``symsg`` for top modules."""
    parts = module.split(".")
    return ".".join(parts[:2]) if len(parts) > 2 else "symsg"


def _unit(module: str) -> str:
    """The layered unit of a module: its package below ``symsg``, or the top-level module."""
    return ".".join(module.split(".")[:2])


def _layer(unit: str) -> int:
    for i, layer in enumerate(LAYERS):
        if unit in layer:
            return i
    raise AssertionError(f"{unit} is in no layer of LAYERS")


def test_cycle_finder_finds_a_planted_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycles():
    cycle = _cycle(_graph())
    assert cycle is None, " -> ".join(cycle)


def test_no_private_names_across_packages():
    modules = _modules()
    bad = [f"{src} imports {dst}.{name}" for src, dst, name in _edges(modules)
           if name is not None and name.startswith("_") and not name.startswith("__")
           and _package_of(src) != _package_of(dst if dst in modules else dst + ".x")]
    assert not bad, bad


def test_every_package_is_in_a_layer():
    for module in _modules():
        _layer(_unit(module))


def test_imports_point_down_the_layers():
    modules = _modules()
    bad = sorted({f"{src} imports {dst}" for src, dst, _ in _edges(modules)
                  if _unit(src) != _unit(dst) and _layer(_unit(dst)) >= _layer(_unit(src))})
    assert not bad, bad
