"""Buffer parameters: load a TOML data file, validate every entry, return immutable records.

Each entry of the data file is an inline table ``key = { value = ..., source = "..." }``; the
schema below names every section and key the model needs. Code holds no buffer numbers: the
defaults live in ``data/buffer.toml``.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from lumped.datafile import DEFAULT_BUFFER_PATH, read_toml
from lumped.errors import GeometryError, ParameterError
from lumped.passages import disc_area_m2

SOURCE_KINDS = ("Table", "Sec.", "derived", "assumed", "calibrated")
PASSAGE_LAWS = ("laminar", "orifice")
"""``[passages] law``: the paper's Hagen-Poiseuille holes and laminar annulus, or every hole by
the orifice law (lumped.passages.orifice_pressure_drop_Pa) and the annulus over all Reynolds
numbers (lumped.passages.annulus_pressure_drop_Pa)."""
ANNULUS_MINOR_LOSSES = ("large_chambers", "bore_area_ratio")
"""``[passages] annulus_minor_losses`` (with law = "orifice"): the gap law's entrance and exit
losses K_in + K_out = 1.5 of a gap between chambers much larger than it (Crane TP-410; the
default), or the area-ratio losses of a square-edged orifice in a pipe of the bore's area
(Rennels & Hudson 2012; lumped.passages.annulus_bore_pressure_drop_Pa): for chambers that span
the taper's bore."""
TAPER_PROFILES = ("linear", "spline")
"""``[annulus] taper_profile``: the paper's linear taper d_7 -> d_6 over taper_length_m, or a
monotone cubic (PCHIP, lumped.taper) through the knots (taper_knot_stroke_m,
taper_knot_diameter_m): diameters within [d_6, d_7] that do not increase along the stroke."""
MIN_TAPER_KNOTS = 2
GAS_MODELS = ("polytropic", "real")
"""``[gas] model``: the paper's polytrope (eq. 8), or real-gas nitrogen with a temperature state
and heat to the wall through a thermal time constant (lumped.real_gas)."""


def optional(default, kind: str = "float", choices: tuple[str, ...] = ()):
    """A parameter the data file may leave out (``default`` then: today's model). ``kind``:
    "float" (positive), "choice" (one of ``choices``), "time_constant" (positive, inf allowed),
    "fraction" (in [0, 1)), "floats" (a list of positive numbers) or "strokes" (a list of
    numbers >= 0)."""
    return field(default=default, metadata={"kind": kind, "choices": choices})


@dataclass(frozen=True)
class Vehicle:
    vehicle_mass_kg: float
    inner_cylinder_mass_kg: float
    spool_mass_kg: float
    gravity_m_s2: float
    landing_speed_m_s: float


@dataclass(frozen=True)
class Oil:
    """The oil; ``bulk_modulus_Pa`` absent: rigid (the paper's), given: compressible chambers
    (with entrained air of volume fraction ``air_fraction`` at atmospheric pressure)."""
    viscosity_Pa_s: float
    density_kg_m3: float
    bulk_modulus_Pa: Optional[float] = optional(None)
    air_fraction: float = optional(0.0, "fraction")


@dataclass(frozen=True)
class Gas:
    """The nitrogen charge; ``model`` "real" needs ``wall_temperature_K`` (the wall's, and the
    gas's at touchdown) and takes ``thermal_time_constant_s`` (inf: adiabatic)."""
    initial_pressure_Pa: float
    polytropic_index: float
    column_length_m: float
    model: str = optional("polytropic", "choice", GAS_MODELS)
    thermal_time_constant_s: float = optional(math.inf, "time_constant")
    wall_temperature_K: Optional[float] = optional(None)


@dataclass(frozen=True)
class Passages:
    """How the holes and the annulus are modelled (PASSAGE_LAWS)."""
    law: str = optional("laminar", "choice", PASSAGE_LAWS)
    annulus_minor_losses: str = optional("large_chambers", "choice", ANNULUS_MINOR_LOSSES)


@dataclass(frozen=True)
class Chambers:
    """Oil volumes at touchdown of the three chambers (needed with compressible oil): the lower
    chamber P2 (it shrinks by A_eff x), the inner chamber Pn (it grows by A_s x_h) and the oil
    of the upper chamber P1 beside the gas."""
    lower_volume_m3: float
    inner_volume_m3: float
    upper_oil_volume_m3: float


@dataclass(frozen=True)
class Cylinders:
    inner_cylinder_bore_m: float
    outer_cylinder_bore_m: float
    effective_area_m2: float
    stroke_end_m: float


@dataclass(frozen=True)
class Holes:
    """A set of identical round holes in parallel."""
    diameter_m: float
    length_m: float
    count: int


@dataclass(frozen=True)
class FlowHole:
    diameter_m: float
    count: int


@dataclass(frozen=True)
class Annulus:
    """The annular chamber around the spool's guide. Its bore tapers from d_7
    (``chamber_large_diameter_m``) at touchdown to d_6 (``chamber_small_diameter_m``):
    ``taper_profile`` "linear" (the paper's) over ``taper_length_m``, or "spline" through the
    knots ``taper_knot_stroke_m`` (m of stroke, increasing, from 0) and
    ``taper_knot_diameter_m`` (m, within [d_6, d_7], not increasing)."""
    chamber_large_diameter_m: float
    chamber_small_diameter_m: float
    fixed_chamber_diameters_m: tuple[float, ...]
    spool_guide_diameter_m: float
    initial_length_m: float
    taper_length_m: float
    taper_profile: str = optional("linear", "choice", TAPER_PROFILES)
    taper_knot_stroke_m: tuple[float, ...] = optional((), "strokes")
    taper_knot_diameter_m: tuple[float, ...] = optional((), "floats")


@dataclass(frozen=True)
class Spool:
    upper_end_diameter_m: float
    spring_stiffness_N_m: float
    spring_preload_m: float
    travel_max_m: float


@dataclass(frozen=True)
class DampingValve:
    """The one-way damping valve as one domain (paper Sec. 4): what the passages leave open."""
    chamber_length_m: float
    spool_pocket_diameter_m: float


@dataclass(frozen=True)
class ParameterRecord:
    """One entry of the data file with its provenance."""
    section: str
    key: str
    value: object
    source: str
    note: str


@dataclass(frozen=True)
class BufferParameters:
    """Validated, immutable parameters of the buffer (SI units)."""
    vehicle: Vehicle
    oil: Oil
    gas: Gas
    cylinders: Cylinders
    inner_holes: Holes
    flow_hole: FlowHole
    spool_holes: Holes
    one_way_valve: Holes
    annulus: Annulus
    spool: Spool
    damping_valve: DampingValve
    passages: Passages = Passages()
    chambers: Optional[Chambers] = None
    path: str = ""
    records: tuple[ParameterRecord, ...] = field(default=(), compare=False, repr=False)

    def with_values(self, updates: dict[tuple[str, str], object]) -> "BufferParameters":
        """Return a copy with ``{(section, key): value}`` replaced, validated again; an optional
        section the copy lacks ([chambers]) is added when ``updates`` gives all of its keys."""
        sections = {}
        for (section, key), value in updates.items():
            if section not in SCHEMA or key not in SCHEMA[section][1]:
                raise ParameterError(f"unknown parameter [{section}] {key}")
            sections.setdefault(section, {})[key] = value
        path = self.path or "<with_values>"
        for name in sorted(name for name in sections if getattr(self, name) is None):
            missing = [key for key in SCHEMA[name][1] if key not in sections[name]]
            if missing:
                raise ParameterError(f"{path}: section [{name}] is absent; to add it, give all "
                                     f"of its keys (missing: {', '.join(missing)})")
        changed = {
            name: (SCHEMA[name][0](**values) if getattr(self, name) is None
                   else dataclasses.replace(getattr(self, name), **values))
            for name, values in sections.items()
        }
        new = dataclasses.replace(self, **changed)
        _check_all_values(new, path)
        _check_options(new, path)
        _check_geometry(new, path)
        return new

    @property
    def is_paper_model(self) -> bool:
        """True when no option of the physical model is on (laminar passages, rigid oil, the
        polytropic gas): the paper's model, every number as it always was."""
        return (self.passages.law == "laminar" and self.oil.bulk_modulus_Pa is None
                and self.gas.model == "polytropic")


def _kind(f: dataclasses.Field) -> str:
    if "kind" in f.metadata:
        return f.metadata["kind"]
    return ("int" if f.type in ("int", int) else "floats" if "tuple" in str(f.type)
            else "float")


def _is_optional(f: dataclasses.Field) -> bool:
    return f.default is not dataclasses.MISSING


# section name -> (record class, {key: kind}); kinds: "float", "int", "floats", "choice",
# "time_constant", "fraction"
SCHEMA: dict[str, tuple[type, dict[str, str]]] = {
    name: (cls, {f.name: _kind(f) for f in dataclasses.fields(cls)})
    for name, cls in [("vehicle", Vehicle), ("oil", Oil), ("gas", Gas), ("cylinders", Cylinders),
                      ("inner_holes", Holes), ("flow_hole", FlowHole), ("spool_holes", Holes),
                      ("one_way_valve", Holes), ("annulus", Annulus), ("spool", Spool),
                      ("damping_valve", DampingValve), ("passages", Passages),
                      ("chambers", Chambers)]
}
OPTIONAL_SECTIONS = ("passages", "chambers")
"""Sections a data file may leave out: absent [passages] is the laminar law, absent [chambers]
rigid oil (then it must be absent)."""


def load_buffer(path: str | Path = DEFAULT_BUFFER_PATH) -> BufferParameters:
    """Load and validate a buffer data file.

    Parameters
    ----------
    path : str or Path
        TOML file in the format of ``data/buffer.toml``.

    Returns
    -------
    BufferParameters
        Immutable, validated parameters.

    Raises
    ------
    ParameterError
        A missing, unknown, non-numeric or non-positive entry (the message names key and file).
    GeometryError
        An impossible geometry (the message names the keys and the file).
    """
    path = Path(path)
    raw = read_toml(path, "parameter file")
    unknown = sorted(set(raw) - set(SCHEMA))
    if unknown:
        raise ParameterError(f"{path}: unknown section [{unknown[0]}]")
    sections, records = {}, []
    for name, (cls, kinds) in SCHEMA.items():
        if name in OPTIONAL_SECTIONS and name not in raw:
            sections[name] = None if name == "chambers" else cls()
            continue
        values, section_records = _read_section(raw.get(name), name, cls, kinds, path)
        sections[name] = cls(**values)
        records.extend(section_records)
    buffer = BufferParameters(**sections, path=str(path), records=tuple(records))
    _check_options(buffer, str(path))
    _check_geometry(buffer, str(path))
    return buffer


def _read_section(table, name, cls, kinds, path):
    if table is None:
        raise ParameterError(f"{path}: missing section [{name}]")
    unknown = sorted(set(table) - set(kinds))
    if unknown:
        raise ParameterError(f"{path}: unknown parameter [{name}] {unknown[0]}")
    optional_keys = {f.name for f in dataclasses.fields(cls) if _is_optional(f)}
    values, records = {}, []
    for key, kind in kinds.items():
        if key not in table and key in optional_keys:
            continue
        if key not in table:
            raise ParameterError(f"{path}: missing parameter [{name}] {key}")
        entry = table[key]
        if not isinstance(entry, dict) or "value" not in entry or "source" not in entry:
            raise ParameterError(
                f"{path}: [{name}] {key} must be an inline table with 'value' and 'source'")
        values[key] = _coerce(entry["value"], kind, f"[{name}] {key}", path,
                              _choices(cls, key))
        _check_source(entry, f"[{name}] {key}", path)
        note = "; ".join(str(entry[k]) for k in ("relation", "why", "range", "fit") if k in entry)
        records.append(ParameterRecord(name, key, values[key], str(entry["source"]), note))
    return values, records


def _choices(cls, key) -> tuple[str, ...]:
    return next(f.metadata.get("choices", ()) for f in dataclasses.fields(cls) if f.name == key)


def _coerce(value, kind, label, path, choices=()):
    if kind == "choice":
        if value not in choices:
            raise ParameterError(f"{path}: {label} must be one of "
                                 f"{', '.join(repr(c) for c in choices)}, got {value!r}")
        return value
    if kind == "time_constant":
        if isinstance(value, (int, float)) and not isinstance(value, bool) \
                and value == math.inf:
            return math.inf
        return _positive_number(value, label, path)
    if kind == "fraction":
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not 0.0 <= value < 1.0:
            raise ParameterError(f"{path}: {label} must be a number in [0, 1), got {value!r}")
        return float(value)
    if kind in ("floats", "strokes"):
        if not isinstance(value, list) or not value:
            raise ParameterError(f"{path}: {label} must be a non-empty list of numbers")
        number = _positive_number if kind == "floats" else _nonnegative_number
        return tuple(number(v, f"{label}[{i}]", path) for i, v in enumerate(value))
    number = _positive_number(value, label, path)
    if kind == "int":
        if number != int(number):
            raise ParameterError(f"{path}: {label} must be a whole number, got {value!r}")
        return int(number)
    return number


def _positive_number(value, label, path):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{path}: {label} must be a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number) or number <= 0.0:
        raise ParameterError(f"{path}: {label} must be positive, got {value!r}")
    return number


def _nonnegative_number(value, label, path):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{path}: {label} must be a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number) or number < 0.0:
        raise ParameterError(f"{path}: {label} must be a number >= 0, got {value!r}")
    return number


def _check_source(entry, label, path):
    source = str(entry["source"])
    if not any(source.startswith(kind) for kind in SOURCE_KINDS):
        raise ParameterError(f"{path}: {label} has source {source!r}; expected one of "
                             f"{', '.join(SOURCE_KINDS)}")
    needs = {"derived": "relation", "assumed": "why", "calibrated": "fit"}
    for kind, key in needs.items():
        if source.startswith(kind) and key not in entry:
            raise ParameterError(f"{path}: {label} is {kind} but gives no '{key}'")


def _check_all_values(buffer, path):
    for name, (cls, kinds) in SCHEMA.items():
        record = getattr(buffer, name)
        if record is None:
            continue
        for key, kind in kinds.items():
            value = getattr(record, key)
            if value is None or value == ():   # an optional entry left out
                continue
            if kind in ("floats", "strokes"):
                _coerce(list(value), kind, f"[{name}] {key}", path)
            else:
                _coerce(value, kind, f"[{name}] {key}", path, _choices(cls, key))


def _check_options(b: BufferParameters, path: str) -> None:
    """The physical model's entries come together or not at all (one error naming the keys)."""
    compressible = b.oil.bulk_modulus_Pa is not None
    if b.oil.air_fraction > 0.0 and not compressible:
        raise ParameterError(f"{path}: [oil] air_fraction needs [oil] bulk_modulus_Pa (entrained "
                             "air makes sense only in compressible oil)")
    if compressible and b.chambers is None:
        raise ParameterError(f"{path}: [oil] bulk_modulus_Pa needs the section [chambers] "
                             "(lower_volume_m3, inner_volume_m3, upper_oil_volume_m3): with "
                             "compressible oil the chamber pressures are states")
    if not compressible and b.chambers is not None:
        raise ParameterError(f"{path}: [chambers] is given but [oil] bulk_modulus_Pa is not: "
                             "the chamber volumes act only with compressible oil")
    if b.passages.annulus_minor_losses != "large_chambers" and b.passages.law != "orifice":
        raise ParameterError(f"{path}: [passages] annulus_minor_losses = "
                             f"{b.passages.annulus_minor_losses!r} needs [passages] law = "
                             "'orifice' (the laminar annulus has no minor losses)")
    real = b.gas.model == "real"
    if real and b.gas.wall_temperature_K is None:
        raise ParameterError(f"{path}: [gas] model = 'real' needs [gas] wall_temperature_K")
    if not real and (b.gas.wall_temperature_K is not None
                     or b.gas.thermal_time_constant_s != math.inf):
        raise ParameterError(f"{path}: [gas] wall_temperature_K and thermal_time_constant_s act "
                             "only with [gas] model = 'real'")
    _check_taper(b, path)


def _check_taper(b: BufferParameters, path: str) -> None:
    """The spline taper's knots: both lists, of one length >= MIN_TAPER_KNOTS, strokes
    increasing from >= 0 to <= [cylinders] stroke_end_m, diameters within [d_6, d_7] that do
    not increase; the linear taper takes no knots (one error naming the key and file)."""
    ann = b.annulus
    strokes, diameters = ann.taper_knot_stroke_m, ann.taper_knot_diameter_m
    if ann.taper_profile == "linear":
        given = [k for k, v in (("taper_knot_stroke_m", strokes),
                                ("taper_knot_diameter_m", diameters)) if v]
        if given:
            raise ParameterError(f"{path}: [annulus] {given[0]} acts only with [annulus] "
                                 "taper_profile = 'spline'")
        return
    for key, values in (("taper_knot_stroke_m", strokes), ("taper_knot_diameter_m", diameters)):
        if len(values) < MIN_TAPER_KNOTS:
            raise ParameterError(f"{path}: [annulus] taper_profile = 'spline' needs [annulus] "
                                 f"{key} with at least {MIN_TAPER_KNOTS} knots, got "
                                 f"{len(values)}")
    if len(strokes) != len(diameters):
        raise ParameterError(f"{path}: [annulus] taper_knot_stroke_m has {len(strokes)} knots, "
                             f"taper_knot_diameter_m {len(diameters)}: one diameter per knot")
    for i in range(1, len(strokes)):
        if not strokes[i] > strokes[i - 1]:
            raise ParameterError(f"{path}: [annulus] taper_knot_stroke_m[{i}] = {strokes[i]} m "
                                 f"does not exceed taper_knot_stroke_m[{i - 1}] = "
                                 f"{strokes[i - 1]} m: the knots must increase along the stroke")
    if strokes[-1] > b.cylinders.stroke_end_m:
        raise ParameterError(f"{path}: [annulus] taper_knot_stroke_m[{len(strokes) - 1}] = "
                             f"{strokes[-1]} m lies beyond [cylinders] stroke_end_m = "
                             f"{b.cylinders.stroke_end_m} m")
    small, large = ann.chamber_small_diameter_m, ann.chamber_large_diameter_m
    for i, d in enumerate(diameters):
        if not small <= d <= large:
            raise ParameterError(f"{path}: [annulus] taper_knot_diameter_m[{i}] = {d} m lies "
                                 f"outside [chamber_small_diameter_m, chamber_large_diameter_m] "
                                 f"= [{small}, {large}] m")
        if i and d > diameters[i - 1]:
            raise ParameterError(f"{path}: [annulus] taper_knot_diameter_m[{i}] = {d} m exceeds "
                                 f"taper_knot_diameter_m[{i - 1}] = {diameters[i - 1]} m: the "
                                 "bore must not widen along the stroke (a monotone taper)")


POLYTROPIC_MAX = 5.0 / 3.0


def _check_geometry(b: BufferParameters, path: str) -> None:
    """Reject impossible geometries with one message naming the keys and the file."""
    guide = b.annulus.spool_guide_diameter_m
    bores = {"[annulus] chamber_small_diameter_m": b.annulus.chamber_small_diameter_m,
             "[annulus] chamber_large_diameter_m": b.annulus.chamber_large_diameter_m}
    bores.update({f"[annulus] fixed_chamber_diameters_m[{i}]": d
                  for i, d in enumerate(b.annulus.fixed_chamber_diameters_m)})
    inner, outer = b.cylinders.inner_cylinder_bore_m, b.cylinders.outer_cylinder_bore_m
    for label, bore in bores.items():
        if guide >= bore:
            raise GeometryError(f"{path}: [annulus] spool_guide_diameter_m = {guide} m is not "
                                f"smaller than {label} = {bore} m: the annular gap would be <= 0")
        if bore >= inner:
            raise GeometryError(f"{path}: {label} = {bore} m is not smaller than [cylinders] "
                                f"inner_cylinder_bore_m = {inner} m: the annular chamber lies "
                                "inside the inner cylinder")
    if b.annulus.chamber_small_diameter_m > b.annulus.chamber_large_diameter_m:
        raise GeometryError(f"{path}: [annulus] chamber_small_diameter_m exceeds "
                            "chamber_large_diameter_m")
    if inner >= outer:
        raise GeometryError(f"{path}: [cylinders] inner_cylinder_bore_m = {inner} m is not "
                            f"smaller than outer_cylinder_bore_m = {outer} m: the inner "
                            "cylinder slides inside the outer one")
    plate = disc_area_m2(inner)
    holes = sum(getattr(b, name).count * disc_area_m2(getattr(b, name).diameter_m)
                for name in ("inner_holes", "flow_hole"))
    if holes >= plate:
        raise GeometryError(f"{path}: [inner_holes] and [flow_hole] open {holes:.4g} m^2, not "
                            f"less than the inner cylinder's bore area {plate:.4g} m^2 (count "
                            "x diameter_m too large)")
    spool_holes = b.spool_holes.count * disc_area_m2(b.spool_holes.diameter_m)
    if spool_holes >= disc_area_m2(b.spool.upper_end_diameter_m):
        raise GeometryError(f"{path}: [spool_holes] count x diameter_m open {spool_holes:.4g} "
                            "m^2, not less than the spool's area ([spool] upper_end_diameter_m)")
    n = b.gas.polytropic_index
    if not 1.0 <= n <= POLYTROPIC_MAX:
        raise ParameterError(f"{path}: [gas] polytropic_index = {n} lies outside [1, "
                             f"{POLYTROPIC_MAX:.4g}] (isothermal to monatomic adiabatic; "
                             "nitrogen 1.0-1.4)")
    if b.spool.upper_end_diameter_m >= b.cylinders.inner_cylinder_bore_m:
        raise GeometryError(f"{path}: [spool] upper_end_diameter_m is not smaller than "
                            "[cylinders] inner_cylinder_bore_m: the spool is wider than its bore")
    outer_area = disc_area_m2(b.cylinders.outer_cylinder_bore_m)
    if b.cylinders.effective_area_m2 >= outer_area:
        raise GeometryError(f"{path}: [cylinders] effective_area_m2 is not smaller than the "
                            "outer cylinder's bore area")
    if b.cylinders.stroke_end_m >= b.gas.column_length_m:
        raise GeometryError(f"{path}: [cylinders] stroke_end_m = {b.cylinders.stroke_end_m} m is "
                            f"not below [gas] column_length_m = {b.gas.column_length_m} m: the "
                            "gas column would vanish before the stroke ends")
    pocket = b.damping_valve.spool_pocket_diameter_m
    if pocket >= guide:
        raise GeometryError(f"{path}: [damping_valve] spool_pocket_diameter_m = {pocket} m is not "
                            f"smaller than [annulus] spool_guide_diameter_m = {guide} m: the "
                            "spool's wall would vanish")
    for name in ("inner_holes", "flow_hole", "spool_holes", "one_way_valve"):
        if getattr(b, name).diameter_m >= b.spool.upper_end_diameter_m:
            raise GeometryError(f"{path}: [{name}] diameter_m is not smaller than the spool")
    if b.chambers is not None:
        _check_chambers(b, path)


def _check_chambers(b: BufferParameters, path: str) -> None:
    """The lower chamber must outlast the stroke, the upper oil the spool's travel."""
    swept = b.cylinders.effective_area_m2 * b.cylinders.stroke_end_m
    if b.chambers.lower_volume_m3 <= swept:
        raise GeometryError(f"{path}: [chambers] lower_volume_m3 = {b.chambers.lower_volume_m3} "
                            f"m^3 is not above A_eff x [cylinders] stroke_end_m = {swept:.4g} "
                            "m^3: the lower chamber would vanish before the stroke ends")
    spool = disc_area_m2(b.spool.upper_end_diameter_m) * b.spool.travel_max_m
    if b.chambers.upper_oil_volume_m3 <= spool:
        raise GeometryError(f"{path}: [chambers] upper_oil_volume_m3 = "
                            f"{b.chambers.upper_oil_volume_m3} m^3 is not above the volume the "
                            f"spool sweeps over its travel ({spool:.4g} m^3)")
