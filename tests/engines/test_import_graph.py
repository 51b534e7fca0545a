"""The layering: no import cycle in granwall, and granwall.kernels stays a numba-only layer."""
import ast
from pathlib import Path

import pytest

import granwall

ROOT = Path(granwall.__file__).parent
# llvmlite is numba's own code generator: kernels/prefetch.py emits an LLVM intrinsic with it
KERNEL_ALLOWED = {"numpy", "numba", "math", "llvmlite"}


def _modules():
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path


def _imports(name, path, top_level_only):
    """Modules of granwall (and third-party roots) imported by a module."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    nodes = tree.body if top_level_only else ast.walk(tree)
    out = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            out.add(mod)
            for a in node.names:  # "from . import x" imports the submodule x
                out.add(f"{mod}.{a.name}")
    return out


def _graph(top_level_only):
    mods = dict(_modules())
    return {m: {i for i in _imports(m, p, top_level_only) if i in mods and i != m}
            for m, p in mods.items()}


def _cycle(graph):
    state, stack = {}, []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                return stack[stack.index(n):] + [n]
            if n not in state:
                found = visit(n)
                if found:
                    return found
        state[m] = 2
        stack.pop()
        return None

    for m in sorted(graph):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


def _without_parents(graph):
    """Drop the edge from a module to the packages that contain it (importing granwall.a.b
    runs granwall/__init__ and granwall/a/__init__ first: that is not a cycle of the layering)."""
    return {m: {n for n in deps if not m.startswith(n + ".")} for m, deps in graph.items()}


@pytest.mark.parametrize("top_level_only", [True, False])
def test_no_import_cycle(top_level_only):
    """None at module level, and none even counting the imports inside functions (the lazy
    imports that keep start-up light must not hide a cycle of the layering either)."""
    cycle = _cycle(_without_parents(_graph(top_level_only)))
    assert cycle is None, " -> ".join(cycle)


def test_kernels_import_only_numpy_numba_math_and_kernels():
    for name, path in _modules():
        if not name.startswith("granwall.kernels"):
            continue
        for mod in _imports(name, path, top_level_only=False):
            root = mod.split(".")[0]
            assert mod.startswith("granwall.kernels") or root in KERNEL_ALLOWED, (name, mod)


def test_the_check_has_teeth():
    """The cycle finder finds a planted cycle."""
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None
