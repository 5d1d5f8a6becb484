"""The library's layout is the one CONTRIBUTING.md describes.

Its table "Where code goes" names, for each module, the modules of bikelib it
may import. These tests read that table and every ``import`` of the library
(top-level or inside a function, found with ``ast``), so a new dependency
that breaks the layering, or a module missing from the table, fails.
"""

import ast
import re
import shutil
import subprocess
import sys

import pytest

from tests.conftest import ROOT

LIBRARY = ROOT / "bikelib"


def layout_table() -> dict[str, set[str] | None]:
    """``{module: modules it may import}`` from CONTRIBUTING.md; ``None`` for "anything above"."""
    text = (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
    section = text[text.index("## Where code goes") :].split("\n## ", 1)[0]
    table: dict[str, set[str] | None] = {}
    for _, module, imports in re.findall(r"^\| (.+?) \| `(\w+)` \| (.+?) \|$", section, re.M):
        table[module] = None if "anything" in imports else set(re.findall(r"`(\w+)`", imports))
    everywhere = [
        m
        for m, imports in re.findall(r"^\| .+? \| `(\w+)` \| (.+?) \|$", section, re.M)
        if "every module" in imports
    ]
    for module, allowed in table.items():
        if allowed is not None and module not in everywhere:
            allowed.update(everywhere)
    return table


def library_modules() -> list[str]:
    """The modules of bikelib by their first name below the package (``exercises`` for its subpackage)."""
    names = {p.stem for p in LIBRARY.glob("*.py") if p.stem != "__init__"}
    return sorted(names | {p.name for p in LIBRARY.iterdir() if (p / "__init__.py").exists()})


def imported_modules(module: str) -> set[str]:
    """The modules of bikelib that ``module`` (its files) imports, by their first name."""
    path = LIBRARY / module
    files = sorted(path.rglob("*.py")) if path.is_dir() else [path.with_suffix(".py")]
    found = set()
    for file in files:
        for node in ast.walk(ast.parse(file.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level > 0:
                depth = len(file.relative_to(LIBRARY).parts) - 1  # 1 inside the subpackage
                if node.level - depth == 1:  # relative to bikelib itself
                    parts = (node.module or "").split(".")
                    found |= {parts[0]} if node.module else {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module == "bikelib":  # from bikelib import model
                found |= {alias.name for alias in node.names}
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [node.module] if isinstance(node, ast.ImportFrom) else [a.name for a in node.names]
                found |= {n.split(".")[1] for n in names if n and n.startswith("bikelib.")}
    return {name for name in found if name in library_modules() and name != module}


def test_the_table_names_every_module_of_the_library():
    assert sorted(layout_table()) == library_modules()


@pytest.mark.parametrize("module", library_modules())
def test_a_module_imports_only_what_the_table_allows(module):
    allowed = layout_table()[module]
    order = list(layout_table())
    if allowed is None:  # "anything above"
        allowed = set(order[: order.index(module)])
    assert imported_modules(module) <= allowed, (
        f"{module} imports {sorted(imported_modules(module) - allowed)}"
    )


@pytest.mark.parametrize("module", library_modules())
def test_a_module_imports_only_modules_above_it(module):
    order = list(layout_table())
    below = set(order[order.index(module) :])
    assert not imported_modules(module) & below, (
        f"{module} imports {sorted(imported_modules(module) & below)}"
    )


def private_imports() -> list[str]:
    """``file: name`` for every private name (``_x``, not a dunder) one module of bikelib imports from another."""
    found = []
    for file in sorted(LIBRARY.rglob("*.py")):
        for node in ast.walk(ast.parse(file.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (
                node.level > 0 or (node.module or "").startswith("bikelib")
            ):
                names = [a.name for a in node.names if a.name.startswith("_") and not a.name.startswith("__")]
                found += [f"{file.relative_to(LIBRARY)}: {name}" for name in names]
    return found


def test_no_module_imports_a_private_name_of_another():
    """A function another module uses is public (CONTRIBUTING.md), with a docstring and a doctest."""
    assert private_imports() == []


def test_the_import_walk_sees_relative_and_lazy_imports():
    assert imported_modules("stable_speeds") == {"errors", "i18n", "model", "parameters", "validation"}
    assert "plotting" in imported_modules("javascript")  # imported inside a function
    assert imported_modules("exercises") == {"errors", "i18n"}  # feedback from encoded answers: no model


def test_lint_ignores_the_copies_that_ordinary_work_leaves(tmp_path):
    """``pip wheel .`` leaves build/lib/bikelib/model.py, whose per-file ignore is written for
    bikelib/model.py only: ruff must skip build/, dist/ and virtual environments (make check)."""
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    for copy in ("build/lib/bikelib", "dist/x", ".venv-extra/lib"):
        (tmp_path / copy).mkdir(parents=True)
        shutil.copy(ROOT / "bikelib" / "model.py", tmp_path / copy / "model.py")
    ruff = [sys.executable, "-m", "ruff", "check", "--no-cache"]
    clean = subprocess.run([*ruff, "."], cwd=tmp_path, capture_output=True, text=True)
    assert clean.returncode == 0, clean.stdout + clean.stderr
    # positive control: the same copy outside those folders is linted, and fails
    shutil.copy(ROOT / "bikelib" / "model.py", tmp_path / "model.py")
    planted = subprocess.run([*ruff, "."], cwd=tmp_path, capture_output=True, text=True)
    assert planted.returncode != 0 and "F841" in planted.stdout, planted.stdout
