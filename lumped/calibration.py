"""Resistance calibration files (written by flow2d via validation.calibrate): TOML with one
table per passage, ``factor`` = R_eff / R_HP, an optional inertial coefficient and optional oil
inertance factors."""
from __future__ import annotations

import math
from pathlib import Path

from lumped.datafile import read_toml
from lumped.errors import ParameterError
from lumped.model import INERTANCE_GROUPS, PASSAGES, Calibration, require_whole_inertance_group

INERTANCE_SUFFIX = "_factor"
MAX_INERTANCE_FACTOR = 10.0   # c far above 4/3 is a unit slip, not a calibration


CALIBRATION_SECTIONS = ("provenance", "passages", "inertial", "inertance")


def load_calibration(path: str | Path) -> Calibration:
    """Read a calibration file: ``[passages.<name>] factor = ...`` for names in PASSAGES, an
    optional ``[inertial] inner_holes_quadratic_Pa_s2_m6`` and an optional
    ``[inertance] <passage>_factor = c`` for the passages of each group of INERTANCE_GROUPS
    (I = c rho L / (n A); a group gets all of its passages' factors or none; other
    ``[inertance]`` keys are provenance).

    Raises
    ------
    ParameterError
        Unknown passage, missing or non-positive factor, unreadable file (named in the message).
    """
    path = Path(path)
    raw = read_toml(path, "calibration file")
    unknown = sorted(set(raw) - set(CALIBRATION_SECTIONS))
    if unknown:
        raise ParameterError(f"{path}: unknown section [{unknown[0]}] in a calibration file "
                             f"(known: {', '.join(CALIBRATION_SECTIONS)}; is it a calibration "
                             "file written by 'hpbuffer calibrate'?)")
    if not any(raw.get(section) for section in CALIBRATION_SECTIONS[1:]):
        raise ParameterError(f"{path}: no [passages.<name>], [inertial] or [inertance] entry in "
                             "a calibration file (is it a calibration file written by "
                             "'hpbuffer calibrate'?)")
    factors = []
    for name, table in raw.get("passages", {}).items():
        if name not in PASSAGES:
            raise ParameterError(f"{path}: unknown passage [passages.{name}]; "
                                 f"known: {', '.join(PASSAGES)}")
        factor = table.get("factor")
        if not isinstance(factor, (int, float)) or not math.isfinite(factor) or factor <= 0:
            raise ParameterError(f"{path}: [passages.{name}] factor must be a positive number")
        factors.append((name, float(factor)))
    quadratic = float(raw.get("inertial", {}).get("inner_holes_quadratic_Pa_s2_m6", 0.0))
    if not math.isfinite(quadratic) or quadratic < 0:
        raise ParameterError(f"{path}: [inertial] inner_holes_quadratic_Pa_s2_m6 must be >= 0")
    return Calibration(tuple(factors), quadratic, inertance_factors(raw.get("inertance", {}), path))


def inertance_factors(table: dict, path: Path) -> tuple[tuple[str, float], ...]:
    """The applied ``<passage>_factor`` entries of an ``[inertance]`` table, validated; keys
    that name no passage (``cfd_factor``, ``note``, ...) are provenance and not read."""
    found = []
    for passage in PASSAGES:
        key = passage + INERTANCE_SUFFIX
        if key not in table:
            continue
        if not any(passage in group for group in INERTANCE_GROUPS):
            raise ParameterError(f"{path}: [inertance] {key} is not supported: only "
                                 f"{', '.join(p for g in INERTANCE_GROUPS for p in g)} (the "
                                 "P2 -> Pn and Pn -> P1 groups of compression) take an inertance")
        value = table[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or not 0.0 < value <= MAX_INERTANCE_FACTOR:
            raise ParameterError(f"{path}: [inertance] {key} must be a number in "
                                 f"(0, {MAX_INERTANCE_FACTOR:g}] (1 plug flow, 4/3 developed "
                                 f"flow), got {value!r}")
        found.append((passage, float(value)))
    try:
        require_whole_inertance_group((name for name, _ in found), INERTANCE_SUFFIX)
    except ParameterError as error:
        raise ParameterError(f"{path}: [inertance] {error}") from None
    return tuple(found)
