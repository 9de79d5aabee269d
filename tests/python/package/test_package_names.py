"""Every documented name works after a plain ``import becca_cpp`` (in a fresh interpreter)."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _fresh(code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


def test_baselines_are_reachable_after_import_becca_cpp():
    result = _fresh("import becca_cpp as bc; print(bc.baselines.OracleAgent.__name__)")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "OracleAgent"


def test_import_becca_cpp_does_not_import_the_submodules_it_does_not_need():
    result = _fresh("import sys, becca_cpp; print('becca_cpp.figures' in sys.modules, 'becca_cpp.gym' in sys.modules)")
    assert result.stdout.split() == ["False", "False"]


def test_an_unknown_attribute_is_an_attribute_error():
    result = _fresh("import becca_cpp as bc\ntry:\n    bc.no_such_thing\nexcept AttributeError as e:\n    print(e)")
    assert "no attribute 'no_such_thing'" in result.stdout


def test_every_bc_dotted_name_in_the_docs_resolves():
    names = set()
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        names |= set(re.findall(r"\bbc\.((?:[A-Za-z_][A-Za-z0-9_]*\.)*[A-Za-z_][A-Za-z0-9_]*)", path.read_text()))
    names = sorted(n for n in names if not n.startswith("gym"))  # bc.gym needs the gym extra
    assert "baselines.OracleAgent" in names
    code = ("import functools, becca_cpp as bc\nbad = []\n"
            f"for name in {names!r}:\n"
            "    try:\n        functools.reduce(getattr, name.split('.'), bc)\n"
            "    except AttributeError:\n        bad.append(name)\nprint(bad)")
    result = _fresh(code)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
