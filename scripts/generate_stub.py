"""Generate python/becca_cpp/_core.pyi, the type stub of the compiled module, from the module.

    python scripts/generate_stub.py            # rewrites python/becca_cpp/_core.pyi
    python scripts/generate_stub.py --out DIR  # writes DIR/becca_cpp/_core.pyi

pybind11-stubgen (pip install ".[typing]") reads the names, types, defaults and docstrings of
the bindings (py::arg in cpp/bindings/); the only edit made here marks the `__hash__ = None`
of the classes that define __eq__ (unhashable, as the module makes them) the way typeshed
does, so mypy accepts the stub. tests/python/package/test_typing.py fails when the committed stub
differs from this output.
"""

import argparse
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
HASH_NONE = "__hash__: typing.ClassVar[None] = None"


def generate(out_dir: pathlib.Path) -> pathlib.Path:
    """Write out_dir/becca_cpp/_core.pyi for the becca_cpp importable here; return its path."""
    subprocess.run([sys.executable, "-m", "pybind11_stubgen", "becca_cpp._core", "--exit-code", "-o", str(out_dir)],
                   check=True)
    stub = out_dir / "becca_cpp" / "_core.pyi"
    lines = [line + "  # type: ignore[assignment]" if line.strip() == HASH_NONE else line
             for line in stub.read_text().split("\n")]
    stub.write_text("\n".join(lines))
    return stub


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "python", help="output root (default: python/)")
    print(generate(parser.parse_args().out))


if __name__ == "__main__":
    main()
