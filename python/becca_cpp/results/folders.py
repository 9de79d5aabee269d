"""Output folders of the experiments: a run never mixes with another, and never looks complete
before it is.

A run writes into a fresh hidden folder beside the target (``.<name>.partial-XXXX``) and
renames it to the target only when every file is written. An interrupted or failed run
removes its partial folder. The target must be missing or empty; with ``force`` an earlier
becca output folder (one holding a ``summary.json``) is replaced as a whole, so no file of
the earlier run survives beside the new ones.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import stat
import tempfile
import time
from pathlib import Path
from typing import Iterator, Union

__all__ = ["check_output_folder", "check_target", "staged_output_folder"]


def check_target(out: Union[str, os.PathLike], example: str = "reach-results") -> Path:
    """``out`` as a Path, or ValueError / FileExistsError: an empty path, a path that is a
    file, the current folder or one of its parents (the root among them), or the root."""
    if str(out) == "":
        raise ValueError(f"the output folder is an empty path; give a folder name, e.g. --out {example}")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise FileExistsError(f"{str(out)!r} exists and is not a folder")
    resolved = path.resolve()
    cwd = Path.cwd().resolve()
    if resolved == cwd or resolved in cwd.parents or resolved == Path(resolved.anchor):
        raise ValueError(f"the output folder {str(out)!r} is the current folder, one of its parents or the "
                         f"root; give a folder of its own, e.g. --out {example}")
    return path


def check_output_folder(out: Union[str, os.PathLike], force: bool = False) -> Path:
    """The target folder as a Path, or ValueError / FileExistsError saying why it is refused.

    Refused: an empty path; a path that is a file; the current folder or one of its parents;
    a non-empty folder unless ``force`` (and with ``force``, a non-empty folder that is not an
    earlier becca output, i.e. holds no ``summary.json``)."""
    path = check_target(out)
    if path.is_dir() and any(path.iterdir()):
        if not force:
            raise FileExistsError(f"the output folder {str(out)!r} is not empty (it holds an earlier run?); "
                                  "choose a new folder, or pass --force to replace it")
        if not _is_becca_output(path):
            raise FileExistsError(f"refusing to replace {str(out)!r} with --force: it holds no summary.json of a "
                                  "becca run, so it is not the output of an earlier becca run; remove it yourself")
    return path


@contextlib.contextmanager
def staged_output_folder(out: Union[str, os.PathLike], force: bool = False) -> Iterator[Path]:
    """Yields a fresh folder to write the run into; on success it becomes ``out``.

    On an exception (KeyboardInterrupt and SystemExit included) the fresh folder is removed
    and ``out`` is left as it was."""
    target = check_output_folder(out, force)
    parent = target.resolve().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=parent))
    except OSError as error:  # named by the folder asked for, not by the hidden one beside it
        raise OSError(error.errno, f"cannot write the output folder {str(out)!r} "
                                   f"({error.strerror or error})") from None
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(staging, 0o777 & ~umask)  # mkdtemp makes it 0700; the output gets a plain mkdir's mode
    try:
        yield staging
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    _move_into_place(staging, target, force)


def _move_into_place(staging: Path, target: Path, force: bool) -> None:
    old = None
    if target.is_dir():
        if not any(target.iterdir()):
            target.rmdir()
        elif force and _is_becca_output(target):
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=staging.parent))
            os.replace(target, old / target.name)
        else:  # something wrote into the target while this run ran: keep both, say where
            kept = staging.with_name(f"{target.name}.new-{time.strftime('%Y%m%d-%H%M%S')}")
            os.replace(staging, kept)
            raise FileExistsError(f"{str(target)!r} was filled by someone else during the run; "
                                  f"this run's complete output is in {str(kept)!r}")
    os.replace(staging, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


# The largest summary.json read to tell a becca output (a summary is tens of KB; a bigger file
# is not one of ours).
_MAX_SUMMARY_BYTES = 64 << 20


def _is_becca_output(path: Path) -> bool:
    """Whether ``path`` holds a summary.json that a becca run wrote: a regular file (a pipe
    would block the read) holding a JSON object with an "experiment" entry."""
    summary = path / "summary.json"
    try:
        info = os.lstat(summary)
        if not stat.S_ISREG(info.st_mode) or info.st_size > _MAX_SUMMARY_BYTES:
            return False
        data = json.loads(summary.read_text())
    except (OSError, ValueError, TypeError, RecursionError):
        return False
    return isinstance(data, dict) and isinstance(data.get("experiment"), str)
