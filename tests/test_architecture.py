"""The import graph of lumped, flow2d and validation, read with ``ast`` (no module is imported).

Every ``import`` and ``from ... import`` counts, at the top of a module and inside its
functions, absolute and relative; only those under ``if TYPE_CHECKING:`` are left out (they
never run). The graph must have

* no cycle between modules (a circle hidden in function-local imports included);
* no import of another module's private name (``from x import _y``);
* no function-local import except of the optional or heavy third-party packages of
  ``LOCAL_IMPORT_ALLOWED`` (each with its reason); in validation/ each such import carries a
  one-line comment saying why, on its line or the line above;
* the layers of the design: lumped never imports flow2d or validation, flow2d never imports
  validation.
"""
from __future__ import annotations

import ast
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("lumped", "flow2d", "validation")
LOCAL_IMPORT_ALLOWED = {
    "matplotlib": "plotting backend: loaded only by the functions that draw",
    "meshio": "VTK writer: loaded only when a field file is written",
    "trimesh": "3-D surfaces: loaded only by the STL import and the surface export",
    "pyamg": "optional algebraic multigrid preconditioner, tried when the direct solve is too big",
    "threadpoolctl": "optional: limits BLAS threads where it is installed",
    "CoolProp": "real-gas nitrogen: takes seconds to import, loaded only by a real-gas model",
    "sympy": "symbolic sources of the manufactured solution, derived only when it is built",
    "distributed": "dask.distributed (its scheduler, comms, tornado) takes about a second to "
                   "import: loaded only when sweep or envelope runs its batches on a cluster",
    "numpy": "one quadrature of lumped.passages: its names and scalar laws load without numpy "
             "(the CLI's parser reads the passage names)",
    "scipy.special": "Bessel functions of Szymanski's start-up series (validation.references."
                     "formulas), loaded only by it: `hpbuffer orifice` imports that module for "
                     "the closed-form resistances and would pay 0.1 s at every start",
}


def local_import_allowed(target: str) -> bool:
    """True when ``target`` is an allow-listed package or a module of one (a dotted entry such
    as ``scipy.special`` allows that subpackage alone)."""
    return any(target == name or target.startswith(name + ".") for name in LOCAL_IMPORT_ALLOWED)
FORBIDDEN_LAYERS = {"lumped": ("flow2d", "validation"), "flow2d": ("validation",)}
COMMENTED_PACKAGES = ("validation",)  # where each function-local import states its reason


@dataclass(frozen=True)
class Import:
    """One imported module (internal to the three packages, or third-party) at one line."""
    source: str
    target: str
    names: tuple[str, ...]
    line: int
    local: bool


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    """{dotted name: file} of every module of the three packages."""
    return {module_name(p): p for package in PACKAGES for p in sorted((ROOT / package).rglob("*.py"))}


MODULES = modules()


def _base(module: str, path: Path, node: ast.ImportFrom) -> str:
    """The absolute module of ``from <node.module> import`` (relative levels resolved)."""
    if not node.level:
        return node.module or ""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for _ in range(node.level - 1):
        package = package.rpartition(".")[0]
    return f"{package}.{node.module}" if node.module else package


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """ids of the import nodes under ``if TYPE_CHECKING:`` (annotations only, never run)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            out |= {id(sub) for stmt in node.body for sub in ast.walk(stmt)
                    if isinstance(sub, (ast.Import, ast.ImportFrom))}
    return out


def _function_nodes(tree: ast.AST) -> set[int]:
    """ids of the import nodes that lie inside a function."""
    inside = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            inside |= {id(sub) for sub in ast.walk(node) if isinstance(sub, (ast.Import,
                                                                            ast.ImportFrom))}
    return inside


def imports_of(module: str, path: Path) -> list[Import]:
    """Every import of ``module``: a ``from X import a`` of a submodule ``X.a`` counts as an
    import of ``X.a``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    local = _function_nodes(tree)
    annotations_only = _type_checking_nodes(tree)
    out = []
    for node in ast.walk(tree):
        if id(node) in annotations_only:
            continue
        if isinstance(node, ast.Import):
            out += [Import(module, a.name, (), node.lineno, id(node) in local) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _base(module, path, node)
            plain = tuple(a.name for a in node.names if f"{base}.{a.name}" not in MODULES)
            out += [Import(module, f"{base}.{a.name}", (), node.lineno, id(node) in local)
                    for a in node.names if f"{base}.{a.name}" in MODULES]
            if plain:
                out.append(Import(module, base, plain, node.lineno, id(node) in local))
    return out


IMPORTS = [i for m, p in MODULES.items() for i in imports_of(m, p)]


def internal(name: str) -> bool:
    return name.split(".")[0] in PACKAGES


def graph() -> dict[str, set[str]]:
    edges = {m: set() for m in MODULES}
    for i in IMPORTS:
        if internal(i.target) and i.target != i.source:
            edges[i.source].add(i.target)
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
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
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def test_the_scan_sees_every_package_and_its_function_local_imports():
    assert {m.split(".")[0] for m in MODULES} == set(PACKAGES)
    assert "validation.cli" in MODULES and any(i.local for i in IMPORTS)


def test_the_cycle_finder_finds_a_circle_through_a_function_local_import():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_scan_reads_function_local_relative_and_type_checking_imports(tmp_path):
    source = ("from typing import TYPE_CHECKING\nfrom . import b\nif TYPE_CHECKING:\n"
              "    from pkg.c import C\ndef f():\n    from .b import _x  # reason\n")
    (tmp_path / "pkg").mkdir()
    path = tmp_path / "pkg" / "a.py"
    path.write_text(source)
    tree = ast.parse(source)
    relative = [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level]
    assert [_base("pkg.a", path, n) for n in relative] == ["pkg", "pkg.b"]
    assert len(_type_checking_nodes(tree)) == 1 and len(_function_nodes(tree)) == 1


def test_no_import_cycle_between_modules():
    found = cycles(graph())
    assert not found, "import cycles (function-local imports counted): " + "; ".join(
        " <-> ".join(c) for c in found)


def test_no_private_name_of_another_module_is_imported():
    private = [f"{i.source}:{i.line} imports {i.target}.{name}" for i in IMPORTS
               for name in i.names + (i.target.rpartition(".")[2],)
               if internal(i.target) and name.startswith("_") and not name.startswith("__")]
    assert not private, "\n".join(private)


def test_function_local_imports_only_of_the_allowed_optional_packages():
    bad = [f"{i.source}:{i.line} imports {i.target} inside a function" for i in IMPORTS
           if i.local and not local_import_allowed(i.target)]
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("package", COMMENTED_PACKAGES)
def test_each_allowed_function_local_import_says_why(package):
    bad = []
    for i in IMPORTS:
        if i.local and i.source.split(".")[0] == package:
            lines = MODULES[i.source].read_text(encoding="utf-8").splitlines()
            if "#" not in lines[i.line - 1] and not lines[i.line - 2].strip().startswith("#"):
                bad.append(f"{i.source}:{i.line} imports {i.target} without a reason comment")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("lower", sorted(FORBIDDEN_LAYERS))
def test_the_layers(lower):
    bad = [f"{i.source}:{i.line} imports {i.target}" for i in IMPORTS
           if i.source.split(".")[0] == lower and i.target.split(".")[0] in FORBIDDEN_LAYERS[lower]]
    assert not bad, "\n".join(bad)


def package_folders() -> set[str]:
    """Every importable package of the code: a folder with an ``__init__.py``."""
    return {".".join(p.parent.relative_to(ROOT).parts)
            for package in PACKAGES for p in (ROOT / package).rglob("__init__.py")}


def test_pyproject_installs_every_package_and_the_data():
    """A subpackage missing from [tool.setuptools] packages would be absent from a
    non-editable install (tests/test_packaging.py installs one)."""
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(setuptools["packages"])
    assert listed - {"hpbuffer_data"} == package_folders()
    assert setuptools["package-dir"]["hpbuffer_data"] == "data"
