"""Safe output: build into a temporary folder beside the target, then swap it in."""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import socket
import tempfile
from contextlib import contextmanager
from pathlib import Path


OUTPUT_MARKER = ".hpbuffer-output"
"""File that every output folder of hpbuffer carries: only such a folder (or an empty one) is
ever replaced."""


class OutputError(Exception):
    """An output path that hpbuffer must not write: it names the path and why."""


EARLIER_LAYOUTS = (("index.html", "summary.json"), ("history.csv", "metrics.json"))
"""Files that mark an output folder of hpbuffer written before OUTPUT_MARKER existed (a report,
a landing): such a folder is replaced like a marked one."""


def _is_hpbuffer_output(folder: Path) -> bool:
    if (folder / OUTPUT_MARKER).is_file():
        return True
    return any(all((folder / name).is_file() for name in layout) for layout in EARLIER_LAYOUTS)


def check_output_folder(target: str | Path, inputs=()) -> Path:
    """The resolved ``target`` if hpbuffer may replace it: absent, empty, or an output of
    hpbuffer (it holds OUTPUT_MARKER, or an earlier version's report or landing files), and
    holding none of the run's ``inputs``.

    Raises
    ------
    OutputError
        ``target`` is a file, a folder with files that hpbuffer did not write (a folder such
        as ``.`` or a home directory is never deleted), or a folder that holds an input.
    """
    target = Path(target).resolve()
    if target.exists() and not target.is_dir():
        raise OutputError(f"{target}: exists and is not a folder; choose a folder for --out")
    if target.is_dir() and any(target.iterdir()) and not _is_hpbuffer_output(target):
        raise OutputError(f"{target}: the folder holds files that hpbuffer did not write (no "
                          f"{OUTPUT_MARKER}); --out replaces its folder whole, so choose a new "
                          "or empty folder (or delete it yourself)")
    for path in inputs:
        if path is not None and target in Path(path).resolve().parents:
            raise OutputError(f"{target}: holds the input {path}, and --out replaces the folder "
                              "whole; choose another folder")
    return target


FIELD_SUFFIXES = (".vtu", ".vtk")
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
TABLE_SUFFIXES = (".csv",)
SURFACE_SUFFIXES = (".stl", ".glb", ".gltf", ".ply", ".obj", ".off")


def check_output_file(path: str | Path | None, option: str, suffixes: tuple[str, ...]) -> None:
    """Before any work: an output file's folder must exist, the path must not be a folder,
    and its suffix must be one that the writer knows (None: the option was not given).

    Raises
    ------
    OutputError
        Naming ``option`` and the path.
    """
    if path is None:
        return
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{option} {path}: is a folder; give a file name ending in "
                          f"{' or '.join(suffixes)}")
    if path.suffix.lower() not in suffixes:
        raise OutputError(f"{option} {path}: unknown format {path.suffix or '(no suffix)'}; "
                          f"use {', '.join(suffixes)}")
    if not path.resolve().parent.is_dir():
        raise OutputError(f"{option} {path}: the folder {path.resolve().parent} does not exist")


STAGING_MARKER = ".hpbuffer-staging"
"""File in each folder that hpbuffer stages an output in: ``HOST PID`` of the run writing it.
Only a folder that carries it, written on this host by a process that is gone, is ever removed
as abandoned."""


def _staging_prefix(target: Path) -> str:
    """Name start of the folders staged beside ``target``: ``.NAME.PID.`` (the writer's pid)."""
    return f".{target.name}.{os.getpid()}."


def _staging_owner() -> str:
    return f"{socket.gethostname()} {os.getpid()}"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):  # another user's, or no pid at all:
        return True                                       # never treated as abandoned
    return True


def remove_abandoned_staging(target: str | Path) -> list[Path]:
    """Remove the folders staged beside ``target`` by runs that are no longer alive (one killed
    with SIGKILL, or a machine that went down, cannot clean up after itself).

    A folder is removed only if its name is ``.NAME.PID.XXXXXXXX`` (as staged_directory makes
    it), it holds STAGING_MARKER naming this host and that PID, and no process has that PID. A
    live run's folder, another host's (a shared file system), and anything else are kept.
    Returns the folders removed."""
    target = Path(target).resolve()
    pattern = re.compile(rf"^\.{re.escape(target.name)}\.(\d+)\.[a-z0-9_]{{8}}$")
    host = socket.gethostname()
    removed = []
    if not target.parent.is_dir():
        return removed
    for path in target.parent.iterdir():
        match = pattern.match(path.name)
        if not (match and path.is_dir()):
            continue
        try:
            owner = (path / STAGING_MARKER).read_text(encoding="utf-8").split()
        except (OSError, UnicodeDecodeError):
            continue
        if owner == [host, match.group(1)] and not _pid_alive(int(match.group(1))):
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed


@contextmanager
def staged_directory(target: str | Path, inputs=()):
    """Yield a temporary folder; on success it replaces ``target`` whole, on failure the
    previous ``target`` is left untouched and the temporary folder removed.

    ``target`` must pass :func:`check_output_folder` with the run's ``inputs`` (checked before
    anything is written); the new folder carries OUTPUT_MARKER. The temporary folder is
    ``.NAME.PID.XXXXXXXX`` beside ``target``, carrying STAGING_MARKER while the run writes;
    one left by a killed run is removed by the next run with the same target
    (:func:`remove_abandoned_staging`)."""
    target = Path(target).resolve()
    old = target.with_name(f".{target.name}.old")
    if old.is_dir() and not target.exists():  # an earlier swap stopped between its renames:
        os.replace(old, target)                # that result is the only copy, restore it
    target = check_output_folder(target, inputs)
    remove_abandoned_staging(target)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=_staging_prefix(target), dir=target.parent))
    except OSError as error:
        raise OutputError(f"{target}: cannot write there ({error.strerror or error})") from None
    try:
        (tmp / STAGING_MARKER).write_text(_staging_owner() + "\n", encoding="utf-8")
    except OSError as error:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputError(f"{target}: cannot write there ({error.strerror or error})") from None
    try:
        yield tmp
        (tmp / STAGING_MARKER).unlink()
        (tmp / OUTPUT_MARKER).write_text("written by hpbuffer; replaced whole by the next run "
                                         "with this --out\n", encoding="utf-8")
        os.chmod(tmp, 0o755)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old.exists():
        shutil.rmtree(old)
    if target.exists():
        os.replace(target, old)
    os.replace(tmp, target)
    shutil.rmtree(old, ignore_errors=True)


def to_jsonable(value):
    """Numbers, dicts and lists ready for json.dumps (non-finite floats become None)."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int,)):
        return value
    number = float(value)
    return number if math.isfinite(number) else None


def dumps(value) -> str:
    return json.dumps(to_jsonable(value), indent=2)


@contextmanager
def atomic_file(path: str | Path):
    """A temporary path beside ``path`` to write; on success it replaces ``path`` at once
    (os.replace), on failure it is removed and an earlier ``path`` stays as it was."""
    target = Path(path)
    handle, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix,
                                   dir=target.resolve().parent)
    os.close(handle)
    try:
        yield Path(tmp)
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
