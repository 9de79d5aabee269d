"""The type stubs of the compiled module (python/becca_cpp/_core.pyi) and the py.typed marker.

The stub is generated from the module by pybind11-stubgen (the names, types and defaults of
the bindings' py::arg and docstrings):

    python scripts/generate_stub.py

test_the_committed_stub_is_the_generated_one fails when the committed stub is stale.
"""

import ast
import inspect
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import becca_cpp
from becca_cpp import _core

PACKAGE = Path(becca_cpp.__file__).resolve().parent
STUB = PACKAGE / "_core.pyi"


def stub_names():
    """{name: set of member names} of the classes in the stub, plus None: module-level names."""
    tree = ast.parse(STUB.read_text())
    names = {None: set()}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[None].add(node.name)
            names[node.name] = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign))
                                and not isinstance(n, ast.AnnAssign)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            names[None].add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names[None].add(node.target.id)
    return names


def test_the_package_ships_the_stub_and_py_typed():
    assert STUB.is_file()
    assert (PACKAGE / "py.typed").is_file()


def test_the_stub_declares_every_public_name_of_the_compiled_module():
    declared = stub_names()
    public = [n for n in dir(_core) if not n.startswith("_")] + ["__version__"]
    assert sorted(set(public) - declared[None]) == []
    for name in public:
        obj = getattr(_core, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            members = {m for m in vars(obj) if not m.startswith("_")}
            assert sorted(members - declared[name]) == [], name


def test_the_stub_documents_every_public_function_and_class():
    tree = ast.parse(STUB.read_text())
    undocumented = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            is_setter = any(isinstance(d, ast.Attribute) and d.attr == "setter" for d in node.decorator_list)
            if not is_setter and not ast.get_docstring(node):
                undocumented.append(node.name)
    assert undocumented == []


GENERATOR = Path(__file__).resolve().parents[3] / "scripts" / "generate_stub.py"


@pytest.mark.skipif(__import__("importlib").util.find_spec("pybind11_stubgen") is None,
                    reason='needs pybind11-stubgen: pip install ".[typing]"')
def test_the_committed_stub_is_the_generated_one(tmp_path):
    result = subprocess.run([sys.executable, str(GENERATOR), "--out", str(tmp_path)], capture_output=True,
                            text=True, cwd=tmp_path, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    generated = (tmp_path / "becca_cpp" / "_core.pyi").read_text()
    assert generated == STUB.read_text(), "python/becca_cpp/_core.pyi is stale: python scripts/generate_stub.py"


@pytest.mark.skipif(__import__("importlib").util.find_spec("mypy") is None, reason='needs mypy: pip install ".[typing]"')
def test_mypy_accepts_the_stub_itself(tmp_path):
    # A copy outside site-packages: mypy given a file inside site-packages takes that folder as
    # a source root, and every module installed there then "shadows" itself.
    copy = tmp_path / "becca_cpp_core_stub" / "_core.pyi"
    copy.parent.mkdir()
    shutil.copy(STUB, copy)
    result = subprocess.run([sys.executable, "-m", "mypy", "--follow-imports=silent", "--no-incremental", str(copy)],
                            capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert result.returncode == 0, result.stdout


def test_the_stub_names_every_parameter():
    # py::arg names in the bindings: no pybind11 placeholder names (arg0, arg1, ...).
    assert re.search(r"\barg[0-9]+\b", STUB.read_text()) is None


def test_snapshot_classes_have_no_constructor_in_the_stub():
    tree = ast.parse(STUB.read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name in ("Plan", "Chain", "SequenceInfo"):
            assert "__init__" not in {n.name for n in node.body if isinstance(n, ast.FunctionDef)}, node.name
            with pytest.raises(TypeError):
                getattr(_core, node.name)()


SNIPPET = """
import numpy as np
import becca_cpp as bc

library = bc.SequenceLibrary(8, max_length=5)
sid: int = library.add(np.eye(8, dtype=bool)[:3])
plans: list[bc.Plan] = library.plans(np.ones(8, dtype=bool), bc.Goal([np.eye(8, dtype=bool)[2]]))
engine = bc.Engine(8)
event: str = engine.observe(np.ones(8, dtype=bool), None)
following: "int | None" = engine.following
world = bc.ArmWorld(seed=1, movement_time=0.4)
tolerance: float = world.params.reach_tolerance
"""

BAD = """
import becca_cpp as bc
bits: str = bc.Engine(8).n_bits
bc.ArmWorld(seed="one")
"""


@pytest.mark.skipif(__import__("importlib").util.find_spec("mypy") is None, reason='needs mypy: pip install ".[typing]"')
def test_mypy_accepts_correct_use_and_rejects_wrong_types(tmp_path):  # runs `python -m mypy`
    env = dict(os.environ)
    if PACKAGE.parent.name not in ("site-packages", "dist-packages"):
        env["MYPYPATH"] = str(PACKAGE.parent)  # a source checkout on PYTHONPATH
    results = {}
    for name, code in (("good", SNIPPET), ("bad", BAD)):
        path = tmp_path / f"{name}.py"
        path.write_text(textwrap.dedent(code))
        results[name] = subprocess.run(
            [sys.executable, "-m", "mypy", "--follow-imports=silent", "--no-incremental", str(path)],
            capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert results["good"].returncode == 0, results["good"].stdout
    bad = results["bad"]
    assert bad.returncode == 1
    assert 'variable has type "str"' in bad.stdout and 'Argument "seed"' in bad.stdout, bad.stdout
