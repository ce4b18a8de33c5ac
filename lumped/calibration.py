"""The resistance calibration (:class:`Calibration`) and its file, read and written here: TOML
with one table per passage, ``factor`` = R_eff / R_HP, an optional inertial coefficient and
optional oil inertance factors (the numbers come from flow2d via validation.calibration.factors).

Only ``[passages.<name>] factor``, ``[inertial] inner_holes_quadratic_Pa_s2_m6`` and
``[inertance] <passage>_factor`` are read by the lumped model; every other key documents where
the number came from (``[provenance]`` and the other keys of each table).

A calibration of the physical model (``hpbuffer calibrate --model physical``) has instead
``[discharge.<passage>]`` tables: ``reynolds`` and ``discharge_coefficient`` of a hole set, or
``reynolds`` and ``friction_factor`` of the annulus (read, :mod:`lumped.discharge`), with
``source`` per point and the ``[rans.<point>]`` provenance of the OpenFOAM points (not read).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from lumped.datafile import read_toml, write_text_atomic
from lumped.discharge import PassageTable
from lumped.errors import ParameterError
from lumped.passages import INERTANCE_GROUPS, PASSAGES

INERTANCE_SUFFIX = "_factor"
MAX_INERTANCE_FACTOR = 10.0   # c far above 4/3 is a unit slip, not a calibration


@dataclass(frozen=True)
class Calibration:
    """Multipliers of the Hagen-Poiseuille resistances, R = factor * R_HP, per passage name,
    an optional inertial term dP = R Q + R2 Q|Q| on the inner-cylinder holes (Pa s^2 m^-6), and
    optional inertance factors c per passage of INERTANCE_GROUPS, I = c rho L / (n A) (none: the
    quasi-steady model; a group has all of its passages' factors or none)."""
    factors: tuple[tuple[str, float], ...] = ()
    inner_holes_quadratic_Pa_s2_m6: float = 0.0
    inertance_factors: tuple[tuple[str, float], ...] = ()
    discharge_tables: tuple[PassageTable, ...] = ()

    def factor(self, passage: str) -> float:
        return dict(self.factors).get(passage, 1.0)

    def table(self, passage: str) -> PassageTable | None:
        """The physical model's table of ``passage`` (C_d, or the annulus' friction factor)."""
        return next((t for t in self.discharge_tables if t.passage == passage), None)

    @property
    def is_laminar(self) -> bool:
        """Whether the calibration holds anything for the paper's laminar model."""
        return bool(self.factors or self.inertance_factors
                    or self.inner_holes_quadratic_Pa_s2_m6)

    def inertance_factor(self, passage: str) -> float | None:
        """c of ``passage`` (1 plug flow, 4/3 developed flow), None where it has none."""
        return dict(self.inertance_factors).get(passage)


def require_whole_inertance_group(passages_with_factor, key_suffix: str = "") -> None:
    """Raise ParameterError unless, for each group of INERTANCE_GROUPS, all of its passages or
    none have an inertance factor (a group's passages share one pressure drop, so they share
    one inertia); the message names the missing ones, each followed by ``key_suffix`` (a
    file's key names)."""
    given = set(passages_with_factor)
    for group in INERTANCE_GROUPS:
        missing = [p + key_suffix for p in group if p not in given]
        if given & set(group) and missing:
            raise ParameterError(
                f"inertance factors must be given for all of "
                f"{', '.join(p + key_suffix for p in group)} (they share one pressure drop) or "
                f"for none; missing {', '.join(missing)}")


CALIBRATION_SECTIONS = ("provenance", "passages", "inertial", "inertance", "discharge", "rans")
TABLE_VALUE_KEYS = {"annulus": "friction_factor"}   # every other passage: discharge_coefficient
CALIBRATION_HEADER = (
    "# Resistance calibration of the lumped model by flow2d (hpbuffer calibrate).\n"
    "# factor = R_eff / R_HP applied by `hpbuffer simulate --calibration FILE`;\n"
    "# cfd_factor is flow2d's R_eff / R_HP on the implied geometry, gci its Roache GCI.\n"
    "# docs/validation.md, 'Buffer passages and calibration', explains every entry.\n\n")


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
    if not any(raw.get(section) for section in CALIBRATION_SECTIONS[1:5]):
        raise ParameterError(f"{path}: no [passages.<name>], [inertial], [inertance] or "
                             "[discharge.<name>] entry in a calibration file (is it a "
                             "calibration file written by 'hpbuffer calibrate'?)")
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
    return Calibration(tuple(factors), quadratic, inertance_factors(raw.get("inertance", {}), path),
                       discharge_tables(raw.get("discharge", {}), path))


def discharge_tables(section: dict, path: Path) -> tuple[PassageTable, ...]:
    """The ``[discharge.<passage>]`` tables: ``reynolds`` and ``discharge_coefficient`` (or the
    annulus' ``friction_factor``), equal-length lists of positive numbers, Re increasing
    (the interpolant's own checks follow when a plant is built)."""
    tables = []
    for name, table in section.items():
        if name not in PASSAGES:
            raise ParameterError(f"{path}: unknown passage [discharge.{name}]; "
                                 f"known: {', '.join(PASSAGES)}")
        key = TABLE_VALUE_KEYS.get(name, "discharge_coefficient")
        reynolds, values = table.get("reynolds"), table.get(key)
        if not (_numbers(reynolds) and _numbers(values) and len(reynolds) == len(values)):
            raise ParameterError(f"{path}: [discharge.{name}] needs 'reynolds' and '{key}', "
                                 "lists of positive numbers of one length")
        if any(b <= a for a, b in zip(reynolds, reynolds[1:])):
            raise ParameterError(f"{path}: [discharge.{name}] reynolds must increase")
        tables.append(PassageTable(name, tuple(map(float, reynolds)), tuple(map(float, values))))
    return tuple(tables)


def _numbers(values) -> bool:
    return (isinstance(values, list) and bool(values) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0
        for v in values))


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


def toml_value(value) -> str:
    """A TOML literal of a number, string, bool or list of those (nan written as a string)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else '"nan"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in value) + "]"
    return '"' + str(value).replace("\\", "\\\\").replace('"', '\\"') + '"'


def toml_table(name: str, entries: dict) -> str:
    """``[name]`` and one ``key = value`` line per entry, then a blank line."""
    return f"[{name}]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in entries.items()) + "\n"


PHYSICAL_CALIBRATION_HEADER = (
    "# Calibration of the physical model by regime (hpbuffer calibrate --model physical).\n"
    "# [discharge.<passage>]: C_d (the annulus: its friction multiplier) against the hole Re,\n"
    "# applied by `hpbuffer simulate --calibration FILE` (lumped.discharge); source per point:\n"
    "# flow2d, openfoam (stored runs, [rans.<point>] their provenance) or correlation.\n"
    "# docs/validation.md, 'Calibration of the physical model by regime', explains every entry.\n\n")


def render_calibration_file(provenance: dict, passages: dict[str, dict], inertial: dict | None,
                            inertance: dict | None = None, discharge: dict | None = None,
                            rans: dict | None = None) -> str:
    """The text of a calibration file that :func:`load_calibration` reads.

    Parameters
    ----------
    provenance : dict
        ``[provenance]``: how the numbers were made (command, version, meshes, ...).
    passages : dict
        ``{passage: entries}``, each a ``[passages.<passage>]`` table with its ``factor``.
    inertial : dict
        ``[inertial]``, with ``inner_holes_quadratic_Pa_s2_m6``.
    inertance : dict, optional
        ``[inertance]``, its ``<passage>_factor`` entries applied (none: no table).
    discharge, rans : dict, optional
        The physical model's ``{passage: entries}`` tables and ``{point: entries}`` RANS
        provenance (``[discharge.<passage>]``, ``[rans.<point>]``).
    """
    header = PHYSICAL_CALIBRATION_HEADER if discharge else CALIBRATION_HEADER
    text = header + toml_table("provenance", provenance)
    for passage, entries in passages.items():
        text += toml_table(f"passages.{passage}", entries)
    if inertial is not None:
        text += toml_table("inertial", inertial)
    if inertance is not None:
        text += toml_table("inertance", inertance)
    for section, tables in (("discharge", discharge), ("rans", rans)):
        for name, entries in (tables or {}).items():
            text += toml_table(f"{section}.{name}", entries)
    return text


def write_calibration_file(path: str | Path, provenance: dict, passages: dict[str, dict],
                           inertial: dict | None, inertance: dict | None = None,
                           discharge: dict | None = None, rans: dict | None = None) -> Path:
    """Write the calibration file of :func:`render_calibration_file` atomically; returns its
    path."""
    path = Path(path)
    write_text_atomic(path, render_calibration_file(provenance, passages, inertial, inertance,
                                                    discharge, rans))
    return path
