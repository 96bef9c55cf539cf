"""The package's structure: layering without import cycles, small files, short functions.

Read with the standard library's `ast`, so it checks the source as written (function-local
imports included, which hide a cycle from the interpreter but not from a reader).
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "demembrane"

#: The most lines a module may have ("no file over ~450 lines", issue 14).
MAX_FILE_LINES = 450
#: The most lines a function may span, decorator to last line, outside compiled kernels.
MAX_FUNCTION_LINES = 80

#: The layers, lowest first: a module may import only from its own layer or below.
LAYERS = [
    {"errors", "scaling", "kernel_cache"},
    {"materials"},
    {"membrane"},
    {"solvers", "parallel"},
    {"analyses"},
    {"cases", "io", "output", "present", "plotting", "reports", "case_analysis", "presets"},
    {"reproduce"},
    {"cli", "explore", "__main__"},
]


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(["demembrane", *parts]), path


#: A result's convenience methods that hand the data it holds to `demembrane.plotting`.
PLOT_METHODS = {"plot", "animate", "to_vtu"}


def _plot_methods(tree) -> set[int]:
    """ids of the import nodes inside a function named as one of `PLOT_METHODS` (a
    result's convenience method, which hands the data it holds to `demembrane.plotting`)."""
    out = set()
    for f in ast.walk(tree):
        if isinstance(f, ast.FunctionDef) and f.name in PLOT_METHODS:
            out |= {id(n) for n in ast.walk(f) if isinstance(n, (ast.Import, ast.ImportFrom))}
    return out


def _imports(name: str, path: Path, upward_plot: bool = True) -> set[str]:
    """Every demembrane module that `name` imports, at any depth of its body.

    With ``upward_plot=False`` the imports inside ``plot`` methods are left out: a result
    may hand itself to the plotting layer above it (the cycle test still counts them, so
    plotting itself must never import an analysis).
    """
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    skip = set() if upward_plot else _plot_methods(tree)
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("demembrane")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if not mod.startswith("demembrane"):
                continue
            out.add(mod)
            # `from . import x` / `from .pkg import mod` may name submodules
            out |= {f"{mod}.{a.name}" for a in node.names}
    return out


def _graph(upward_plot: bool = True):
    modules = dict(_modules())
    graph = {}
    for name, path in modules.items():
        deps = {d for d in _imports(name, path, upward_plot) if d in modules and d != name}
        graph[name] = deps
    return graph


def _cycles(graph):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def _is_package_init(name: str) -> bool:
    return (PACKAGE.joinpath(*name.split(".")[1:]) / "__init__.py").exists()


def test_no_import_cycles():
    # a package's __init__ re-exports its modules, which import siblings through it only if
    # written `from . import x`; the edges into an __init__ from its own submodules are the
    # re-export pattern, not a cycle of meaning, so they are left out
    graph = _graph()
    for name, deps in graph.items():
        graph[name] = {
            d
            for d in deps
            if not (_is_package_init(d) and name.startswith(d + ".") and d != "demembrane")
        }
    assert _cycles(graph) == []


def _layer(name: str) -> int:
    top = name.split(".")[1] if "." in name else "__init__"
    for i, layer in enumerate(LAYERS):
        if top in layer:
            return i
    return len(LAYERS)  # the top-level package re-exports everything


def test_imports_flow_one_way():
    bad = []
    for name, deps in _graph(upward_plot=False).items():
        if name == "demembrane":
            continue
        for d in deps:
            if d != "demembrane" and _layer(d) > _layer(name):
                bad.append(f"{name} -> {d}")
    assert bad == []


def test_files_are_small():
    big = [
        f"{name}: {n} lines"
        for name, path in _modules()
        if (n := len(path.read_text().splitlines())) > MAX_FILE_LINES
    ]
    assert big == []


def _compiled(node) -> bool:
    return any("njit" in ast.unparse(d) or "jit(" in ast.unparse(d) for d in node.decorator_list)


def test_functions_are_short():
    long = []
    for name, path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _compiled(node):
                first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
                lines = node.end_lineno - first + 1
                if lines > MAX_FUNCTION_LINES:
                    long.append(f"{name}.{node.name}: {lines} lines")
    assert long == []
