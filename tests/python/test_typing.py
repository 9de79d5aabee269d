"""The type stubs of the compiled module (python/becca_cpp/_core.pyi) and the py.typed marker."""

import ast
import inspect
import os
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


@pytest.mark.skipif(shutil.which("mypy") is None and
                    __import__("importlib").util.find_spec("mypy") is None,
                    reason='needs mypy: pip install ".[typing]"')
def test_mypy_accepts_correct_use_and_rejects_wrong_types(tmp_path):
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
