"""The package's architecture, checked from its source with ``ast``: no import circle, no import from a lower
layer to a higher one (lazy imports inside functions included), and no function over :data:`MAX_LINES` lines.

The layers, bottom to top, are :data:`LAYERS`; a module may import its own layer and those below it. The
package's ``__init__`` (the facade that re-exports the public names) and ``__main__`` stand outside the
layers, but take part in the circle check.
"""

from __future__ import annotations

import ast
from pathlib import Path

import avglove

ROOT = Path(avglove.__file__).parent

LAYERS = (
    "_version",
    "errors",
    "files",
    "results",
    "progress",
    "thesis",
    "limits",
    "io",
    "uff",
    "core",
    "solvers",
    "excitation",
    "config",
    "plotting",
    "metrics",
    "report",
    "parallel",
    "optimize",
    "studies",
    "serve",
    "reproduce",
    "cli",
)
"""Bottom to top (``docs/guide/layout.md``)."""

MAX_LINES = 120
"""The longest function or method, counted from its ``def`` to its last line, decorators aside."""

MAX_FILE_LINES = 800
"""The longest source file."""

MAX_COMMAND_LINES = 400
"""The longest module of ``cli/``: a command parses, refuses, calls and prints."""

GUIDE = Path(__file__).resolve().parents[1] / "docs" / "guide" / "layout.md"
"""The layout guide, which names every module and the layers."""


def _name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def _imports(module: str, path: Path) -> set[str]:
    """The package's modules that ``module`` imports, anywhere in its body."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                candidate = f"{target}.{alias.name}"
                found.add(candidate if candidate in MODULES else target)
    return {name for name in found if name in MODULES and name != module}


GRAPH = {module: _imports(module, path) for module, path in MODULES.items()}


def _layer(module: str) -> int | None:
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else None


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    circles = []
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    circles.append(sorted(component))
    return circles


def test_every_module_has_a_layer():
    outside = [m for m in MODULES if _layer(m) is None and m not in ("avglove", "avglove.__main__")]
    assert not outside, f"modules in no layer of LAYERS: {outside}"


def test_no_import_circle():
    assert not _circles(GRAPH), f"import circles: {_circles(GRAPH)}"


def test_the_circle_check_finds_a_circle():
    assert _circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _circles({"a": {"b"}, "b": set()}) == []


def test_no_import_runs_up_the_layers():
    upward = [
        f"{module} -> {target}"
        for module, targets in GRAPH.items()
        for target in sorted(targets)
        if _layer(module) is not None and _layer(target) is not None and _layer(target) > _layer(module)
    ]
    assert not upward, "imports from a lower layer to a higher one: " + "; ".join(upward)


def test_lazy_imports_are_seen():
    """An import inside a function counts: ``cli.power`` imports ``metrics.power`` only in ``run``."""
    source = (ROOT / "cli" / "power.py").read_text()
    assert (
        "    from ..metrics.power import" in source and "avglove.metrics.power" in GRAPH["avglove.cli.power"]
    )


def _lengths(source: str, where: str) -> list[tuple[str, int]]:
    """``(name, lines)`` of every function and method of ``source``, from its ``def`` to its last line."""
    return [
        (f"{where}:{node.lineno} {node.name}", node.end_lineno - node.lineno + 1)
        for node in ast.walk(ast.parse(source, where))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
    ]


def test_no_function_is_too_long():
    lengths = [entry for module, path in MODULES.items() for entry in _lengths(path.read_text(), module)]
    long = [f"{name} ({n} lines)" for name, n in lengths if n > MAX_LINES]
    assert not long, f"functions over {MAX_LINES} lines: " + "; ".join(long)


def test_no_source_file_is_too_long():
    long = [
        f"{module} ({n} lines)"
        for module, path in MODULES.items()
        if (n := len(path.read_text().splitlines()))
        > (MAX_COMMAND_LINES if ".cli." in module else MAX_FILE_LINES)
    ]
    assert not long, f"files over {MAX_FILE_LINES} lines (cli/: {MAX_COMMAND_LINES}): " + "; ".join(long)


def _guide_blocks() -> list[str]:
    text = GUIDE.read_text("utf-8")
    return [block.split("\n", 1)[1] for block in text.split("```text")[1:]]


def test_the_layout_guide_names_every_module_and_the_layers():
    """docs/guide/layout.md's tree names every package and module of src/avglove; its layer rule is LAYERS."""
    import re

    tree, layers = (block.split("```")[0] for block in _guide_blocks()[:2])
    words = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", tree))
    unnamed = [m for m in MODULES if m.count(".") and m.rsplit(".", 1)[1] not in words | {"__main__"}]
    assert not unnamed, f"modules the layout guide does not name: {unnamed}"
    assert tuple(" ".join(layers.split()).split(", ")) == LAYERS, layers


def test_the_length_check_counts_every_line():
    source = (
        "@decorator\ndef f(x):\n    y = x\n\n    return y\n\n\nclass A:\n    def g(self):\n        pass\n"
    )
    assert _lengths(source, "m") == [("m:2 f", 4), ("m:9 g", 2)]
