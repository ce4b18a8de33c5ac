"""Where the project's data files are, read its TOML files with one clear error, rewrite
values in a buffer data file in place, keeping its comments and provenance, and write a text
file atomically.

The data (buffer.toml, paper_reported.toml, calibration.toml, buffer_fit.json, regression/)
lie in the repository's data/ folder, which installs as the package ``hpbuffer_data``:
:data:`DATA_DIR` is that package's folder, so it is data/ itself in a source checkout and in an
editable install (``pip install -e .``), and the installed copy after ``pip install .``. The
commands that rewrite data files write into data/ of a checkout and refuse the installed copy
(:func:`writable_data_file`).
"""
from __future__ import annotations

import importlib.resources
import os
import re
import tomllib
from pathlib import Path

from lumped.errors import ParameterError


def _data_dir() -> Path:
    """The folder of the package ``hpbuffer_data`` (data/ when the project is not installed)."""
    try:
        return Path(importlib.resources.files("hpbuffer_data")).resolve()
    except ModuleNotFoundError:
        checkout = Path(__file__).resolve().parents[1]
        if (checkout / "pyproject.toml").is_file():  # a source checkout run without installing
            return checkout / "data"
        raise ModuleNotFoundError("hpbuffer's data package 'hpbuffer_data' is not installed "
                                  "beside lumped/: reinstall hpbuffer (pip install .)") from None


DATA_DIR = _data_dir()
# data/ of a source checkout (writable by the commands), not an installed copy.
DATA_IN_CHECKOUT = (DATA_DIR.parent / "pyproject.toml").is_file()
DEFAULT_BUFFER_PATH = DATA_DIR / "buffer.toml"
PHYSICAL_BUFFER_PATH = DATA_DIR / "buffer_physical.toml"   # the physical model, all options on
DEFAULT_REPORTED_PATH = DATA_DIR / "paper_reported.toml"
DEFAULT_CALIBRATION_PATH = DATA_DIR / "calibration.toml"
REGRESSION_DIR = DATA_DIR / "regression"


def shown_path(path: str | Path) -> str:
    """``path`` as provenance records it: ``data/<name>`` for a data file, relative to the
    source checkout for another file inside it, else absolute."""
    path = Path(path).resolve()
    if path.is_relative_to(DATA_DIR):
        return (Path("data") / path.relative_to(DATA_DIR)).as_posix()
    if DATA_IN_CHECKOUT and path.is_relative_to(DATA_DIR.parent):
        return path.relative_to(DATA_DIR.parent).as_posix()
    return str(path)


def writable_data_file(path: str | Path, instead: str) -> Path:
    """``path``, to be rewritten by a command; ``instead`` says what to do when it is refused.

    Raises
    ------
    ParameterError
        ``path`` lies in an installed copy of the data (``pip install .``), which a reinstall
        would replace and which may be read-only: only data/ of a source checkout is rewritten.
    """
    path = Path(path)
    if not DATA_IN_CHECKOUT and path.resolve().is_relative_to(DATA_DIR):
        raise ParameterError(f"{path} is in the installed copy of hpbuffer's data ({DATA_DIR}), "
                             f"which is not rewritten: {instead}")
    return path


_SECTION = re.compile(r"^\s*\[([A-Za-z0-9_]+)\]\s*$")
_VALUE = re.compile(r"^(\s*(?P<key>[A-Za-z0-9_]+)\s*=\s*\{\s*value\s*=\s*)(?P<value>[^,}]+)(.*)$")


def read_toml(path: str | Path, what: str) -> dict:
    """The TOML table of ``path``, a ``what`` ("parameter file", "calibration file").

    Raises
    ------
    ParameterError
        One message naming the file: missing, a folder or unreadable, not text, not TOML.
    """
    path = Path(path)
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ParameterError(f"{what} not found: {path}") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as error:
        raise ParameterError(f"{path}: {what} cannot be read as a TOML text file "
                             f"({type(error).__name__})") from None
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(f"{path}: {what} is not valid TOML: {error}") from None


def update_values(path: str | Path, updates: dict[tuple[str, str], float],
                  significant: int = 7) -> None:
    """Replace ``value = ...`` of the entries ``{(section, key): value}`` (atomic write).

    Raises
    ------
    ParameterError
        If an entry is not found in the file.
    """
    path = Path(path)
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    pending = dict(updates)
    section = None
    for i, line in enumerate(lines):
        header = _SECTION.match(line)
        if header:
            section = header.group(1)
            continue
        match = _VALUE.match(line)
        if match and (section, match.group("key")) in pending:
            value = pending.pop((section, match.group("key")))
            lines[i] = f"{match.group(1)}{value:.{significant}g}{match.group(4)}\n"
    if pending:
        (section, key), _ = next(iter(pending.items()))
        raise ParameterError(f"{path}: no entry [{section}] {key} to update")
    write_text_atomic(path, "".join(lines))


def with_section_entries(text: str, section: str, entries: dict[str, str],
                         where: str = "parameter file") -> str:
    """``text`` of a data file with the lines ``{key: line}`` set in ``[section]``: a line
    already there for the key is replaced in place, a new one goes after the section's last
    entry; comments and every other line are kept.

    Raises
    ------
    ParameterError
        ``[section]`` is not in the text.
    """
    lines = text.splitlines(keepends=True)
    pending, section_now, last = dict(entries), None, None
    for i, line in enumerate(lines):
        header = _SECTION.match(line)
        if header:
            section_now = header.group(1)
            continue
        key = _VALUE.match(line)
        if section_now == section and key:
            last = i
            if key.group("key") in pending:
                lines[i] = pending.pop(key.group("key")).rstrip("\n") + "\n"
    if last is None:
        raise ParameterError(f"{where}: no section [{section}] with entries to extend")
    lines[last + 1:last + 1] = [line.rstrip("\n") + "\n" for line in pending.values()]
    return "".join(lines)


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write a UTF-8 text file through a temporary sibling and an atomic rename (a reader
    never sees half a file); the parent folders are made as needed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)
