"""The package's layers: no module imports one above its own (an import inside a function
counts; one only for type checking does not), so that the library stands without its command
line, studio and batch, and each stage without the stages after it.

    model <- solve <- geometry <- animate <- render <- exchange <- speech <- behaviour <- fit
        <- api
        <- cli, studio, batch

(``errors``, ``validate``, ``yamlio``, ``atomic``, ``ahead``, ``sharing``, ``compiled`` and
``colour`` are below them all; ``precompile`` runs the commands, above them all.) ``KNOWN`` lists the imports that still cross a
layer, each with why; the test fails on a new one, and on a listed one that is gone (strike it).
"""

from __future__ import annotations

import ast
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1] / "src" / "structface"
LAYERS = (("errors", "validate", "yamlio", "atomic", "ahead", "sharing", "compiled", "colour",
           "structface"), ("model",), ("solve",), ("geometry",), ("animate",),
          ("render",), ("exchange",), ("speech",), ("behaviour",), ("fit",), ("api",),
          ("cli", "studio", "batch", "firstrun", "__main__"), ("precompile",))
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}
KNOWN: dict[tuple[str, str], str] = {}


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "structface"


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return isinstance(test, ast.Name) and test.id == "TYPE_CHECKING" or \
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"


def _imports(tree: ast.AST):
    """Every structface module a module imports, at any depth, but under TYPE_CHECKING."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _type_checking(node):
            stack.extend(node.orelse)
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0 and \
                node.module.split(".")[0] == "structface":
            if node.module == "structface":
                yield from (f"structface.{a.name}" for a in node.names)
            else:
                yield node.module
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.split(".")[0] == "structface")
        stack.extend(ast.iter_child_nodes(node))


def _modules():
    """(module name, its imports) for every module of the package."""
    for path in sorted(SOURCE.rglob("*.py")):
        parts = path.relative_to(SOURCE).with_suffix("").parts
        parts = parts[:-1] if parts[-1] == "__init__" else parts
        yield ".".join(("structface",) + parts), \
            list(_imports(ast.parse(path.read_text(encoding="utf-8"))))


def _crossings() -> dict[tuple[str, str], list[str]]:
    found: dict[tuple[str, str], list[str]] = {}
    for module, imports in _modules():
        here = _layer(module)
        for target in imports:
            there = _layer(target)
            if there == "__version__":
                continue
            if RANK.get(there, 0) > RANK[here]:
                found.setdefault((here, there), []).append(f"{module} -> {target}")
    return found


def test_every_package_has_a_layer():
    packages = {p.name for p in SOURCE.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    modules = {p.stem for p in SOURCE.glob("*.py") if p.stem != "__init__"}
    assert packages | modules <= set(RANK)


def test_no_module_imports_a_layer_above_its_own():
    crossings = _crossings()
    new = {k: v for k, v in crossings.items() if k not in KNOWN}
    assert not new, new
    gone = set(KNOWN) - set(crossings)
    assert not gone, f"no longer crossed (strike from KNOWN): {gone}"


def test_no_two_packages_import_each_other():
    """No circles, within a layer too, but the two that ``KNOWN`` crossings make."""
    edges = {(_layer(module), _layer(target)) for module, imports in _modules()
             for target in imports if _layer(target) not in (_layer(module), "__version__")}
    circles = {tuple(sorted(e)) for e in edges if (e[1], e[0]) in edges}
    assert circles == {tuple(sorted(pair)) for pair in KNOWN}, circles


def test_the_renderer_interface_names_no_backend():
    """Backends are found by what they declare (``RENDERER``), not imported by name."""
    from structface.render.base import backends, get_renderer
    from structface.render.raster import RasterRenderer

    base = SOURCE / "render" / "base.py"
    below = {"structface.errors", "structface.sharing"}         # the bottom layer's
    assert not [m for m in _imports(ast.parse(base.read_text())) if m not in below
                and not m.startswith("structface.render.base")]
    assert backends() == {"raster": RasterRenderer}
    assert isinstance(get_renderer("raster"), RasterRenderer)
