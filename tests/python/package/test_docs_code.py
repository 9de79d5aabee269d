"""Every Python code block of README.md and docs/*.md runs verbatim.

The blocks of one file run in order in one namespace (a later block may use an earlier one's
names, as a reader following the page would), in a temporary folder (blocks write files). A
block that cannot run here is marked by an HTML comment on the line before its fence,
``<!-- no-run: the reason -->``; the test checks that every such mark gives a reason.
"""

import contextlib
import io
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
DOCS = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)
NO_RUN = re.compile(r"<!--\s*no-run:(.*?)-->\s*$")


def blocks(path: Path):
    """(line, code, no-run reason or None) of every ```python block of ``path``."""
    text = path.read_text(encoding="utf-8")
    out = []
    for match in BLOCK.finditer(text):
        before = text[:match.start()].rstrip("\n").rsplit("\n", 1)[-1]
        mark = NO_RUN.search(before)
        out.append((text[:match.start()].count("\n") + 1, match.group(1),
                    None if mark is None else mark.group(1).strip()))
    return out


def test_the_docs_have_python_blocks():
    assert sum(len(blocks(p)) for p in DOCS) >= 10


@pytest.mark.parametrize("path", [p for p in DOCS if blocks(p)], ids=lambda p: p.name)
def test_python_blocks_run_verbatim(path, tmp_path, monkeypatch):
    if any("gymnasium" in code for _, code, _ in blocks(path)):
        pytest.importorskip("gymnasium")
    if any("stable_baselines3" in code for _, code, _ in blocks(path)):
        pytest.importorskip("stable_baselines3")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__docs__"}
    try:
        for line, code, reason in blocks(path):
            if reason is not None:
                assert reason, f"{path.name}:{line}: a no-run mark needs a reason"
                continue
            with contextlib.redirect_stdout(io.StringIO()):
                try:
                    exec(compile(code, f"{path.name}:{line}", "exec"), namespace)
                except Exception as error:  # name the block in the failure
                    raise AssertionError(f"{path.name}, block at line {line}: "
                                         f"{type(error).__name__}: {error}") from error
    finally:
        for value in namespace.values():  # environments and their worker processes
            close = getattr(value, "close", None)
            if callable(close) and type(value).__module__.split(".")[0] in ("gymnasium", "stable_baselines3",
                                                                            "becca_cpp"):
                with contextlib.suppress(Exception):
                    close()
    assert os.getcwd() == str(tmp_path)
