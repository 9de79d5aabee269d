"""The package's modules import each other without a circle, and the lab's layers one way only.

Every module of python/becca_cpp is parsed (AST, never imported); every import statement
counts, at module level and inside functions alike, so a function-local import cannot hide
a circle. An import of ``a.b.c`` is an edge to ``a.b.c`` and to the packages ``a.b`` and
``a`` (Python runs their ``__init__`` first), except the importing module's own enclosing
packages, which are already being imported; ``from a import b`` is an edge to the submodule
``a.b`` when there is one, else to ``a``.

The lab's layers (becca_cpp.results' docstring): results < experiments < sweep < cli.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[3] / "python" / "becca_cpp"

# Lower layers must not import upper ones (each a list of module-name prefixes).
LAYERS = (
    ("becca_cpp.results",),
    ("becca_cpp.experiments",),
    ("becca_cpp.sweep",),
    ("becca_cpp.cli", "becca_cpp.__main__"),
)


def _modules(root: Path) -> dict:
    """Module name -> (path or None for a compiled module, is a package)."""
    modules = {}
    for path in sorted(root.rglob("*")):
        if "__pycache__" in path.parts or path.suffix not in (".py", ".so", ".pyd", ".pyi"):
            continue
        parts = list(path.relative_to(root.parent).parts)
        parts[-1] = parts[-1].split(".")[0]
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        name = ".".join(parts)
        if path.suffix == ".py":
            modules[name] = (path, is_package)
        else:
            modules.setdefault(name, (None, False))
    return modules


def _absolute(module: str, is_package: bool, target, level: int) -> str:
    if level == 0:
        return target
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (level - 1)]
    return ".".join(base + ([target] if target else []))


def import_graph(root: Path = PACKAGE) -> dict:
    """{module: {imported module: [line, ...]}} over the package's own modules."""
    modules = _modules(root)
    graph: dict = {name: {} for name in modules}

    def add(source: str, target: str, line: int) -> None:
        if target != root.name and not target.startswith(root.name + "."):
            return
        parts = target.split(".")
        for i in range(1, len(parts) + 1):
            name = ".".join(parts[:i])
            own_parent = source.startswith(name + ".")
            if name in modules and name != source and (not own_parent or name == target):
                graph[source].setdefault(name, []).append(line)

    for name, (path, is_package) in modules.items():
        if path is None:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    add(name, alias.name, node.lineno)
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(name, is_package, node.module, node.level)
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    add(name, sub if sub in modules else base, node.lineno)
    return graph


def cycles(graph: dict) -> list:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _layer(module: str):
    for i, prefixes in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return i
    return None


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    assert len(graph) > 40  # the parse found the package's modules
    found = cycles(graph)
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_a_layer_imports_only_its_own_layer_and_the_ones_below():
    wrong = []
    for source, targets in import_graph().items():
        below = _layer(source)
        for target, lines in targets.items():
            above = _layer(target)
            if below is not None and above is not None and above > below:
                wrong.append(f"{source} -> {target} (line {lines[0]})")
    assert not wrong, "imports from a higher layer: " + ", ".join(wrong)


@pytest.mark.parametrize("source, expected", [
    ("import a.b.c\n", {"a.b", "a.b.c"}),            # and the package a.b, run first
    ("from a import b\n", {"a.b"}),                  # a submodule
    ("from a import VALUE\n", {"a"}),                # a name of the package
    ("from .b import c\n", {"a.b", "a.b.c"}),
    ("def g():\n    from .b.c import x\n", {"a.b", "a.b.c"}),  # inside a function
])
def test_the_graph_sees_module_level_and_function_local_imports(tmp_path, source, expected):
    # a throwaway package: a/ with the subpackage a/b/ holding the module c, and a/e.py
    root = tmp_path / "a"
    (root / "b").mkdir(parents=True)
    for name in ("__init__.py", "b/__init__.py", "b/c.py"):
        (root / name).write_text("")
    (root / "e.py").write_text(source)
    assert set(import_graph(root)["a.e"]) == expected


def test_a_circle_through_a_function_local_import_is_found(tmp_path):
    root = tmp_path / "a"
    root.mkdir()
    (root / "__init__.py").write_text("")
    (root / "x.py").write_text("from . import y\n")
    (root / "y.py").write_text("def f():\n    from .x import g\n")
    assert cycles(import_graph(root)) == [["a.x", "a.y"]]
