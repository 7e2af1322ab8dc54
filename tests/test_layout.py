"""The package layout (docs/architecture.md): the independent checker imports nothing of the
planners, nothing outside the command line imports it, and the top level holds only the core
modules while every sub-folder is a package that pyproject.toml ships.

The package is located with ``importlib`` (under CI that is the installed wheel, not the
source tree); pyproject.toml is read from the repository that holds this file.
"""

from __future__ import annotations

import ast
import importlib.util
import tomllib
from pathlib import Path

import pytest

PLANNERS = ("auvopt.baseline", "auvopt.nlp")
CORE_MODULES = {"__init__", "__main__", "errors", "waypoint", "mission", "trajectory"}
PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def package_dir(name: str) -> Path:
    """The folder of the package ``name`` as Python imports it."""
    spec = importlib.util.find_spec(name)
    assert spec is not None and spec.submodule_search_locations, name
    return Path(next(iter(spec.submodule_search_locations)))


def imported_modules(path: Path, package: str) -> list[tuple[int, str]]:
    """(line, absolute dotted name) of every module that ``path`` (a module of ``package``)
    imports, and of every name imported from a module (``from auvopt import nlp`` names
    ``auvopt.nlp``); relative imports are resolved against ``package``."""
    out: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1])
                module = f"{base}.{node.module}" if node.module else base
            else:
                module = node.module or ""
            out.append((node.lineno, module))
            out += [(node.lineno, f"{module}.{alias.name}") for alias in node.names]
    return out


def test_the_checker_imports_nothing_of_the_planners() -> None:
    root = package_dir("auvopt.verify")
    files = sorted(root.rglob("*.py"))
    assert files, root
    bad = []
    for path in files:
        sub = path.parent.relative_to(root).parts
        package = ".".join(("auvopt", "verify", *sub))
        for line, name in imported_modules(path, package):
            if any(name == p or name.startswith(p + ".") for p in PLANNERS):
                bad.append(f"{path}:{line}: {name}")
    assert not bad, "auvopt.verify must not import the planners:\n" + "\n".join(bad)


#: the modules outside ``auvopt.cli`` that may import it: ``python -m auvopt`` runs it
CLI_ENTRY_POINTS = {"auvopt/__main__.py"}


def test_only_the_command_line_imports_the_command_line() -> None:
    """``auvopt.cli`` may import every part of the package, and nothing outside it (the
    environment, the planners, the checker, the output, ...) imports ``auvopt.cli``: the
    command line's grammar (its specs, their files) is not the library's."""
    root = package_dir("auvopt")
    cli = root / "cli"
    files = sorted(p for p in root.rglob("*.py") if cli not in p.parents
                   and p.relative_to(root.parent).as_posix() not in CLI_ENTRY_POINTS)
    assert len(files) > 50, root
    bad = []
    for path in files:
        package = ".".join(("auvopt", *path.parent.relative_to(root).parts))
        for line, name in imported_modules(path, package):
            if name == "auvopt.cli" or name.startswith("auvopt.cli."):
                bad.append(f"{path}:{line}: {name}")
    assert not bad, "only auvopt.cli may import auvopt.cli:\n" + "\n".join(bad)


def test_top_level_modules_are_the_core_and_folders_are_listed_packages() -> None:
    root = package_dir("auvopt")
    modules = {p.stem for p in root.glob("*.py")}
    assert modules <= CORE_MODULES, sorted(modules - CORE_MODULES)
    folders = sorted({p.parent for p in root.rglob("*.py")} - {root})
    packages = {".".join(("auvopt", *f.relative_to(root).parts)) for f in folders}
    missing_init = [str(f) for f in folders if not (f / "__init__.py").is_file()]
    assert not missing_init, f"folders with .py files but no __init__.py: {missing_init}"
    if not PYPROJECT.is_file():
        pytest.skip(f"{PYPROJECT} not found: the package list is not checked")
    with PYPROJECT.open("rb") as stream:
        listed = set(tomllib.load(stream)["tool"]["setuptools"]["packages"])
    unlisted = sorted(packages - listed)
    assert not unlisted, f"packages missing from [tool.setuptools] packages: {unlisted}"


def test_the_wheel_ships_py_typed_and_the_license() -> None:
    """PEP 561: the type hints are for the users too; the MIT licence travels with it."""
    assert (package_dir("auvopt") / "py.typed").is_file()
    if not PYPROJECT.is_file():
        pytest.skip(f"{PYPROJECT} not found: the package data is not checked")
    with PYPROJECT.open("rb") as stream:
        meta = tomllib.load(stream)
    assert "py.typed" in meta["tool"]["setuptools"]["package-data"]["auvopt"]
    project = meta["project"]
    assert project["license"] == "MIT"
    assert not [c for c in project["classifiers"] if c.startswith("License ::")]
    assert "Typing :: Typed" in project["classifiers"]
    for name in project["license-files"]:
        assert (PYPROJECT.parent / name).is_file(), name
    assert "pandas" in project["optional-dependencies"]
    tests_need = " ".join(project["optional-dependencies"]["test"])
    assert "pandas" in tests_need and "xarray" in tests_need


#: the layers of ``auvopt.nlp``, lowest first: a module imports (at run time) only modules
#: of lower layers, so the walk from ``plan`` to the solver goes one way
#: (``prepare -> tries -> solve -> accept``; docs/architecture.md). Imports under
#: ``if TYPE_CHECKING:`` (annotations only) are exempt.
NLP_LAYERS: list[set[str]] = [
    {"options", "clock", "layout", "attitude", "compiled", "guess_env", "spline_field", "sqp"},
    {"models"},
    {"extras", "guess", "proofs", "crabbed", "state"},
    {"transcription", "candidates"},
    {"solvers", "prepared"},
    {"instance"},
    {"result", "tries", "relaxed"},
    {"acceptance"},
    {"outcome", "replan"},
    {"planner"},
    {"sweep", "team"},
]


def _runtime_nlp_imports(path: Path) -> list[tuple[int, str]]:
    """(line, first module name below ``auvopt.nlp``) of the run-time imports of ``path``:
    every import outside an ``if TYPE_CHECKING:`` block, function-level ones included."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    typing_only = {id(sub) for node in ast.walk(tree)
                   if isinstance(node, ast.If) and isinstance(node.test, ast.Name)
                   and node.test.id == "TYPE_CHECKING" for sub in ast.walk(node)}
    out = []
    for node in ast.walk(tree):
        if id(node) in typing_only or not isinstance(node, ast.ImportFrom) or node.level:
            continue
        parts = (node.module or "").split(".")
        if parts[:2] == ["auvopt", "nlp"] and len(parts) > 2:
            out.append((node.lineno, parts[2]))
    return out


def test_nlp_modules_import_only_lower_layers() -> None:
    root = package_dir("auvopt.nlp")
    layer = {name: k for k, names in enumerate(NLP_LAYERS) for name in names}
    found = {p.relative_to(root).parts[0].removesuffix(".py") for p in root.iterdir()
             if p.suffix == ".py" or (p / "__init__.py").is_file()} - {"__init__"}
    assert found == set(layer), f"modules without a layer: {sorted(found - set(layer))}"
    bad = []
    for path in sorted(root.rglob("*.py")):
        own = path.relative_to(root).parts[0].removesuffix(".py")
        if own == "__init__":
            continue
        for line, target in _runtime_nlp_imports(path):
            if target != own and layer[target] >= layer[own]:
                bad.append(f"{path.relative_to(root)}:{line} imports auvopt.nlp.{target}")
    assert not bad, "imports against the layers of auvopt.nlp:\n" + "\n".join(bad)


def test_acceptance_gives_a_verdict_and_never_calls_the_planner() -> None:
    path = package_dir("auvopt.nlp") / "acceptance.py"
    names = {name for _, name in imported_modules(path, "auvopt.nlp")}
    assert not {"auvopt.nlp.planner", "auvopt.nlp.outcome"} & names
