"""The one configuration boundary: library stages never import the spec nor name a YAML key."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "runpattern"
#: Library stages below the spec layer (the simulator's side is checked with its own stage).
STAGES = ("pattern", "robot", "kinematics", "sim", "analysis", "report")
#: Top-level sections of a spec file: a string literal starting "<section>." is a spec key.
SPEC_SECTIONS = ("gait", "pattern", "preview", "sim", "gravity", "robot")


def _modules(stage: str) -> list[Path]:
    return sorted((PACKAGE / stage).rglob("*.py"))


def _imported_modules(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports, lazy imports included."""
    package = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module or ""
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


@pytest.mark.parametrize("stage", STAGES)
def test_no_stage_module_imports_the_spec(stage: str) -> None:
    modules = _modules(stage)
    assert modules
    for path in modules:
        imported = _imported_modules(path)
        assert "runpattern.spec" not in imported, path


@pytest.mark.parametrize("stage", STAGES)
def test_importing_a_stage_loads_no_spec_module(stage: str) -> None:
    names = [
        ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        for path in _modules(stage)
    ]
    code = (
        "import importlib, sys\n"
        f"for name in {names!r}:\n"
        "    importlib.import_module(name)\n"
        "print('runpattern.spec' in sys.modules)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "False"


def test_pattern_code_names_no_spec_key() -> None:
    prefixes = tuple(f"{section}." for section in SPEC_SECTIONS)
    for path in _modules("pattern"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                assert not node.value.startswith(prefixes), (path, node.value)
