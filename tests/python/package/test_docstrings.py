"""Every public class and function of becca_cpp has a docstring (Python layer and compiled module)."""

import importlib
import inspect
import pkgutil
import re

import pytest

import becca_cpp
from becca_cpp import _core

# Optional dependencies: a module needing one that is missing is skipped, not failed.
OPTIONAL = {"gymnasium", "stable_baselines3", "torch"}

# Members of the compiled module whose pybind11 binding has no docstring yet (the stub,
# _core.pyi, documents them for editors). Listed so that no new gap slips in; remove a name
# here when its binding gets a docstring.
CORE_GAPS: set = set()  # bindings known to lack a docstring (none now)


def python_modules():
    names = ["becca_cpp"] + [m.name for m in pkgutil.walk_packages(becca_cpp.__path__, "becca_cpp.")
                             if not m.name.endswith("__main__") and m.name != "becca_cpp._core"]
    return names


def public_objects(module):
    for name in getattr(module, "__all__", []):
        try:
            obj = getattr(module, name)  # a lazily imported name may need an optional dependency
        except ImportError as error:
            if error.name and error.name.split(".")[0] in OPTIONAL:
                continue  # its own module is checked (or skipped) by its own case
            raise
        if (inspect.isclass(obj) or inspect.isfunction(obj)) and obj.__module__.startswith("becca_cpp") \
                and not obj.__module__.startswith("becca_cpp._core"):
            yield name, obj


def has_doc(obj) -> bool:
    return bool((getattr(obj, "__doc__", None) or "").strip())


@pytest.mark.parametrize("module_name", python_modules())
def test_python_module_public_names_have_docstrings(module_name):
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        if error.name and error.name.split(".")[0] in OPTIONAL:
            pytest.skip(f"{module_name} needs the optional dependency {error.name}")
        raise
    missing = [] if has_doc(module) else [module_name]
    for name, obj in public_objects(module):
        if not has_doc(obj):
            missing.append(name)
        if inspect.isclass(obj):
            for member, value in vars(obj).items():
                if member.startswith("_"):
                    continue
                function = value.fget if isinstance(value, property) else getattr(value, "__func__", value)
                if inspect.isfunction(function) and not has_doc(function):
                    missing.append(f"{name}.{member}")
    assert missing == []


def core_doc(obj, name) -> bool:
    """A docstring beyond pybind11's generated signature lines."""
    lines = [line for line in (getattr(obj, "__doc__", None) or "").splitlines() if line.strip()]
    signature = re.compile(rf"^(\d+\. )?{re.escape(name)}\(|^Overloaded function")
    return any(not signature.match(line) for line in lines)


def test_compiled_module_public_names_have_docstrings():
    missing = set()
    for name in dir(_core):
        obj = getattr(_core, name)
        if name.startswith("_") or not (inspect.isclass(obj) or callable(obj)):
            continue
        if not core_doc(obj, name):
            missing.add(name)
        if inspect.isclass(obj):
            for member, value in vars(obj).items():
                if not member.startswith("_") and not core_doc(value, member):
                    missing.add(f"{name}.{member}")
    assert sorted(missing - CORE_GAPS) == []   # a new undocumented binding
    assert sorted(CORE_GAPS - missing) == []   # a gap was fixed: drop it from CORE_GAPS
