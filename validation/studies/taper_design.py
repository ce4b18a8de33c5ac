"""Taper design (``hpbuffer optimize-taper``): the variable damper's bore profile d(x) that
minimises the worst overload over a landing envelope, with no bottoming and a stroke margin.

The bore is a monotone cubic through ``knots`` knots equally spaced over [annulus]
taper_length_m ([annulus] taper_profile = "spline", lumped.taper). The search variables are
fractions u_k in [0, 1], one per knot, of the diameter range [d_6, d_7] still left
("stick-breaking"):

    d_k = d_7 - (d_7 - d_6) (1 - prod_{j <= k} (1 - u_j)),

so every point of the box [0, 1]^n is a taper that does not widen and stays within today's
bounds (by construction, no constraint needed), and the paper's linear taper is the point
u_0 = 0, u_k = 1 / (n - k), which starts the search.

A candidate is scored over the envelope's landings (lumped.simulate_many) by Deb's feasibility
rule written as one number: a taper that meets the constraints scores its worst overload in g;
one that does not scores INFEASIBLE_SCORE_G plus its violation in mm, so that any feasible
taper beats any infeasible one and among infeasible ones the smaller violation wins. The
violation sums, over the landings, the stroke beyond the allowed one (stroke_end - margin),
for a landing that bottoms out also the stroke it would still need to stop at its peak force
(1/2 m v_b^2 / F_max, v_b its speed at the end of stroke), and FAILED_LANDING_VIOLATION_M for a
landing that fails (no maximum stroke by t_end). The search is scipy's differential evolution
(Storn & Price 1997), seeded, with the linear taper in its first population; its best never
scores worse than the linear taper's.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import differential_evolution

from lumped import ParameterError, load_buffer, simulate_many
from lumped.datafile import read_toml
from lumped.integration import RTOL_RANGE
from lumped.parameters import BufferParameters
from lumped.plant import min_landing_mass_kg

MIN_KNOTS = 4
INFEASIBLE_SCORE_G = 1000.0
"""The score of a taper that violates the constraints, before its violation in mm is added: above
any overload a landing of this buffer reaches (tens of g)."""
FAILED_LANDING_VIOLATION_M = 1.0
"""The violation counted for a landing that fails (no maximum stroke by t_end), m."""
POINTS = ("corners+centre", "grid")
DEFAULTS = {"knots": 5, "popsize": 2, "generations": 2, "t_end_s": 0.5}
"""The entries a spec may leave out (``[envelope] points`` "corners+centre", ``grid`` [3, 3],
``[model] rtol`` the model's default, ``[search] seed`` 0): a short search (docs/taper.md)."""
SPEC_KEYS = {
    "model": {"params", "t_end_s", "rtol"},
    "envelope": {"v0_m_s", "mass_kg", "points", "grid"},
    "constraints": {"stroke_margin_m"},
    "taper": {"knots"},
    "search": {"popsize", "generations", "seed"},
}


@dataclass(frozen=True)
class TaperSpec:
    """What ``optimize-taper`` searches over: the envelope, the constraint, the knots, the
    search (units in the names; paths resolved)."""
    path: str
    params_path: Path
    v0_range_m_s: tuple[float, float]
    mass_range_kg: tuple[float, float]
    points: str
    grid: tuple[int, int]
    stroke_margin_m: float
    knots: int
    popsize: int
    generations: int
    seed: int
    t_end_s: float
    rtol: float | None


def load_spec(path: str | Path, seed: int | None = None) -> TaperSpec:
    """Read and check a spec file (``data/taper_spec.toml`` shows every entry; DEFAULTS those
    it may leave out).

    Parameters
    ----------
    path : str or Path
        The TOML spec; ``[model] params`` is relative to its folder.
    seed : int, optional
        Overrides ``[search] seed``.

    Raises
    ------
    ParameterError
        An unknown, missing or bad entry (the message names the entry and the file).
    """
    path = Path(path)
    raw = read_toml(path, "taper spec")
    for section, table in raw.items():
        if section not in SPEC_KEYS or not isinstance(table, dict):
            raise ParameterError(f"{path}: unknown section [{section}] (known: "
                                 f"{', '.join(SPEC_KEYS)})")
        unknown = sorted(set(table) - SPEC_KEYS[section])
        if unknown:
            raise ParameterError(f"{path}: unknown entry [{section}] {unknown[0]}")
    entry = _SpecReader(path, raw)
    spec = TaperSpec(
        path=str(path),
        params_path=(path.parent / entry.text("model", "params")).resolve(),
        v0_range_m_s=entry.range("envelope", "v0_m_s"),
        mass_range_kg=entry.range("envelope", "mass_kg"),
        points=entry.choice("envelope", "points", POINTS, "corners+centre"),
        grid=entry.grid("envelope", "grid"),
        stroke_margin_m=entry.number("constraints", "stroke_margin_m", minimum=0.0),
        knots=entry.whole("taper", "knots", MIN_KNOTS, DEFAULTS["knots"]),
        popsize=entry.whole("search", "popsize", 1, DEFAULTS["popsize"]),
        generations=entry.whole("search", "generations", 1, DEFAULTS["generations"]),
        seed=entry.whole("search", "seed", 0, 0) if seed is None else _seed(seed),
        t_end_s=entry.number("model", "t_end_s", 0.0, strict=True,
                             value=raw.get("model", {}).get("t_end_s", DEFAULTS["t_end_s"])),
        rtol=entry.tolerance("model", "rtol"),
    )
    return spec


def _seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError(f"--seed must be a whole number >= 0, got {seed!r}")
    return seed


class _SpecReader:
    """The spec's entries, each checked with one error naming ``[section] key`` and the file."""

    def __init__(self, path: Path, raw: dict):
        self.path, self.raw = path, raw

    def _get(self, section, key, default=None):
        value = self.raw.get(section, {}).get(key, default)
        if value is None:
            raise ParameterError(f"{self.path}: missing entry [{section}] {key}")
        return value

    def _fail(self, section, key, what, value):
        raise ParameterError(f"{self.path}: [{section}] {key} must be {what}, got {value!r}")

    def text(self, section, key):
        value = self._get(section, key)
        if not isinstance(value, str) or not value:
            self._fail(section, key, "a file name", value)
        return value

    def number(self, section, key, minimum, strict=False, value=None):
        value = self._get(section, key) if value is None else value
        ok = (isinstance(value, (int, float)) and not isinstance(value, bool)
              and math.isfinite(value) and (value > minimum if strict else value >= minimum))
        if not ok:
            self._fail(section, key, f"a number {'>' if strict else '>='} {minimum:g}", value)
        return float(value)

    def tolerance(self, section, key):
        """A relative tolerance within lumped.integration.RTOL_RANGE, or None when absent."""
        if key not in self.raw.get(section, {}):
            return None
        value = self.number(section, key, 0.0, strict=True)
        if not RTOL_RANGE[0] <= value <= RTOL_RANGE[1]:
            self._fail(section, key, f"within [{RTOL_RANGE[0]:g}, {RTOL_RANGE[1]:g}]", value)
        return value

    def whole(self, section, key, minimum, default=None):
        value = self._get(section, key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            self._fail(section, key, f"a whole number >= {minimum}", value)
        return int(value)

    def choice(self, section, key, choices, default):
        value = self._get(section, key, default)
        if value not in choices:
            self._fail(section, key, f"one of {', '.join(repr(c) for c in choices)}", value)
        return value

    def range(self, section, key):
        value = self._get(section, key)
        if not isinstance(value, list) or len(value) != 2:
            self._fail(section, key, "[low, high]", value)
        low, high = (self.number(section, key, 0.0, strict=True, value=v) for v in value)
        if not low <= high:
            self._fail(section, key, "[low, high] with low <= high", value)
        return low, high

    def grid(self, section, key):
        value = self._get(section, key, [3, 3])
        if (not isinstance(value, list) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, int) or v < 1 for v in value)):
            self._fail(section, key, "[speeds, masses], two whole numbers >= 1", value)
        return int(value[0]), int(value[1])


def envelope_cases(spec: TaperSpec, buffer: BufferParameters) -> pd.DataFrame:
    """The envelope's landings as simulate_many's cases (``v0`` m/s, ``mass`` kg, ``t_end``,
    ``rtol``): the four corners of speed x mass and the centre, or a grid.

    Raises
    ------
    ParameterError
        A mass of the envelope not above lumped.plant.min_landing_mass_kg (the buffer would
        not compress), or a stroke margin that leaves no stroke.
    """
    lightest = min_landing_mass_kg(buffer)
    if not spec.mass_range_kg[0] > lightest:
        raise ParameterError(f"{spec.path}: [envelope] mass_kg starts at "
                             f"{spec.mass_range_kg[0]:g} kg, not above {lightest:.0f} kg, whose "
                             f"weight equals the gas preload P0 A_eff ({buffer.path}): the "
                             "buffer would not compress")
    if not spec.stroke_margin_m < buffer.cylinders.stroke_end_m:
        raise ParameterError(f"{spec.path}: [constraints] stroke_margin_m = "
                             f"{spec.stroke_margin_m:g} m leaves no stroke ([cylinders] "
                             f"stroke_end_m = {buffer.cylinders.stroke_end_m:g} m)")
    (v_low, v_high), (m_low, m_high) = spec.v0_range_m_s, spec.mass_range_kg
    if spec.points == "grid":
        speeds, masses = (np.linspace(v_low, v_high, spec.grid[0]),
                          np.linspace(m_low, m_high, spec.grid[1]))
        pairs = [(v, m) for v in speeds for m in masses]
    else:
        pairs = [(v_low, m_low), (v_low, m_high), (v_high, m_low), (v_high, m_high),
                 ((v_low + v_high) / 2, (m_low + m_high) / 2)]
    pairs = list(dict.fromkeys((float(v), float(m)) for v, m in pairs))  # a point range: once
    cases = pd.DataFrame(pairs, columns=["v0", "mass"])
    cases["t_end"] = spec.t_end_s
    if spec.rtol is not None:
        cases["rtol"] = spec.rtol
    return cases


def population_size(spec: TaperSpec) -> int:
    """Members of differential evolution's population: popsize x knots, at least 5 (scipy's)."""
    return max(5, spec.popsize * spec.knots)


def knot_strokes_m(buffer: BufferParameters, knots: int) -> np.ndarray:
    """``knots`` strokes equally spaced over [0, [annulus] taper_length_m], m."""
    return np.linspace(0.0, buffer.annulus.taper_length_m, knots)


def diameters_from_fractions(buffer: BufferParameters, fractions) -> np.ndarray:
    """The knots' diameters (m) of the fractions u_k (module docstring): not increasing, within
    [d_6, d_7] (clipped against round-off)."""
    large = buffer.annulus.chamber_large_diameter_m
    small = buffer.annulus.chamber_small_diameter_m
    left = np.cumprod(1.0 - np.clip(np.asarray(fractions, dtype=float), 0.0, 1.0))
    diameters = np.clip(large - (large - small) * (1.0 - left), small, large)
    return np.minimum.accumulate(diameters)


def linear_fractions(knots: int) -> np.ndarray:
    """The fractions u_k of the paper's linear taper: u_0 = 0, u_k = 1 / (n - k)."""
    return np.array([0.0] + [1.0 / (knots - k) for k in range(1, knots)])


def spline_buffer(buffer: BufferParameters, diameters_m) -> BufferParameters:
    """``buffer`` with the spline taper through ``diameters_m`` at knot_strokes_m."""
    strokes = knot_strokes_m(buffer, len(diameters_m))
    return buffer.with_values({
        ("annulus", "taper_profile"): "spline",
        ("annulus", "taper_knot_stroke_m"): tuple(float(x) for x in strokes),
        ("annulus", "taper_knot_diameter_m"): tuple(float(d) for d in diameters_m)})


@dataclass(frozen=True)
class EnvelopeOutcome:
    """One taper over the envelope: each landing's metrics (``v0``, ``mass``, stroke_max_m,
    overload_max_g, bottomed_out, error, violation_m) and the score's parts."""
    landings: pd.DataFrame
    worst_overload_g: float
    violation_m: float
    stroke_limit_m: float

    @property
    def feasible(self) -> bool:
        return self.violation_m == 0.0

    @property
    def score(self) -> float:
        """The worst overload in g when feasible; else INFEASIBLE_SCORE_G + violation in mm."""
        if self.feasible:
            return self.worst_overload_g
        return INFEASIBLE_SCORE_G + self.violation_m * 1e3


def stroke_limit_m(buffer: BufferParameters, spec: TaperSpec) -> float:
    """The largest stroke allowed: stroke_end - margin, m."""
    return buffer.cylinders.stroke_end_m - spec.stroke_margin_m


def landing_violation_m(row, limit_m: float, body_mass_extra_kg: float) -> float:
    """One landing's constraint violation in m (module docstring)."""
    if row["error"]:
        return FAILED_LANDING_VIOLATION_M
    excess = max(0.0, float(row["stroke_max_m"]) - limit_m)
    if bool(row["bottomed_out"]):
        body_kg = float(row["mass"]) + body_mass_extra_kg
        excess += 0.5 * body_kg * float(row["final_speed_m_s"]) ** 2 / float(row["force_max_N"])
    return excess


def evaluate_envelope(buffer: BufferParameters, cases: pd.DataFrame,
                      limit_m: float) -> EnvelopeOutcome:
    """Land ``buffer`` on every case (lumped.simulate_many) and score it."""
    metrics = simulate_many(buffer, cases)
    landings = pd.concat([cases[["v0", "mass"]], metrics], axis=1)
    extra = buffer.vehicle.inner_cylinder_mass_kg
    landings["violation_m"] = [landing_violation_m(row, limit_m, extra)
                               for row in landings.to_dict(orient="records")]
    done = landings[landings["error"] == ""]
    worst = float(done["overload_max_g"].max()) if len(done) else math.nan
    return EnvelopeOutcome(landings, worst, float(landings["violation_m"].sum()), limit_m)


@dataclass(frozen=True)
class TaperObjective:
    """The search's score of fractions u (picklable, for worker processes)."""
    buffer: BufferParameters
    cases: pd.DataFrame
    limit_m: float

    def __call__(self, fractions) -> float:
        diameters = diameters_from_fractions(self.buffer, fractions)
        return evaluate_envelope(spline_buffer(self.buffer, diameters), self.cases,
                                 self.limit_m).score


@dataclass(frozen=True)
class TaperSearch:
    """The search's outcome: the best fractions and diameters, its score, the evaluations and
    one row per generation (``generation``, ``best_score``, ``evaluations``, ``elapsed_s``)."""
    fractions: tuple[float, ...]
    diameters_m: tuple[float, ...]
    strokes_m: tuple[float, ...]
    score: float
    linear_score: float
    evaluations: int
    message: str
    trace: pd.DataFrame


def search_taper(buffer: BufferParameters, spec: TaperSpec, mapper=map,
                 report=None) -> TaperSearch:
    """Differential evolution over the fractions (module docstring), seeded by ``spec.seed``.

    Parameters
    ----------
    buffer : BufferParameters
        The model (its linear taper is the start).
    spec : TaperSpec
        The envelope, the constraint and the search's size.
    mapper : callable
        ``map``-like: evaluates the objective over a population in order (a process pool's
        map runs it in parallel with the same result).
    report : callable, optional
        Called with each trace row (dict) as a generation ends: progress.
    """
    cases = envelope_cases(spec, buffer)
    objective = TaperObjective(buffer, cases, stroke_limit_m(buffer, spec))
    start = linear_fractions(spec.knots)
    rows, began = [], time.perf_counter()
    counter = _CountingMap(mapper)

    def callback(intermediate_result):
        rows.append({"generation": len(rows) + 1, "best_score": float(intermediate_result.fun),
                     "evaluations": counter.count, "elapsed_s": time.perf_counter() - began})
        if report is not None:
            report(rows[-1])

    result = differential_evolution(
        objective, [(0.0, 1.0)] * spec.knots, maxiter=spec.generations, popsize=spec.popsize,
        rng=np.random.default_rng(spec.seed), x0=start, init="latinhypercube", polish=False,
        tol=0.0, atol=0.0,   # every generation of the budget (the scores sit near 1000 when
        # infeasible, where a relative spread test would stop the search at once)
        updating="deferred", workers=counter, callback=callback)
    linear_score = counter.first_score
    diameters = diameters_from_fractions(buffer, result.x)
    return TaperSearch(tuple(float(u) for u in result.x), tuple(float(d) for d in diameters),
                       tuple(float(x) for x in knot_strokes_m(buffer, spec.knots)),
                       float(result.fun), linear_score, counter.count, str(result.message),
                       pd.DataFrame(rows, columns=["generation", "best_score", "evaluations",
                                                   "elapsed_s"]))


class _CountingMap:
    """``mapper`` that counts the evaluations and keeps the first one's score (the first
    population's first member is ``x0``, the linear taper)."""

    def __init__(self, mapper):
        self.mapper, self.count, self.first_score = mapper, 0, math.nan

    def __call__(self, func, iterable):
        scores = list(self.mapper(func, iterable))
        if self.count == 0 and scores:
            self.first_score = float(scores[0])
        self.count += len(scores)
        return scores


@dataclass(frozen=True)
class TaperComparison:
    """The paper's linear taper and the optimised one, each landed again over the envelope
    (independently of the search's numbers)."""
    linear: EnvelopeOutcome
    optimised: EnvelopeOutcome

    def table(self) -> pd.DataFrame:
        """One row per landing: v0, mass, then stroke, overload, bottomed for both tapers."""
        columns = ["stroke_max_m", "overload_max_g", "force_max_N", "bottomed_out",
                   "violation_m", "error"]
        left = self.linear.landings[["v0", "mass"]].rename(columns={"v0": "v0_m_s",
                                                                    "mass": "mass_kg"})
        parts = [left]
        for name, outcome in (("linear", self.linear), ("optimised", self.optimised)):
            # (a failed landing has only its error: its metrics columns are NaN)
            parts.append(outcome.landings.reindex(columns=columns).add_prefix(f"{name}_"))
        return pd.concat(parts, axis=1)

    def summary(self) -> pd.DataFrame:
        """Worst overload, largest stroke, landings bottomed, violation and score of both."""
        rows = []
        for name, outcome in (("linear", self.linear), ("optimised", self.optimised)):
            frame = outcome.landings.reindex(columns=["stroke_max_m", "bottomed_out", "error"])
            rows.append({"taper": name, "worst_overload_g": outcome.worst_overload_g,
                         "stroke_max_m": float(frame["stroke_max_m"].max()),
                         "stroke_limit_m": outcome.stroke_limit_m,
                         "bottomed": int((frame["bottomed_out"] == True).sum()),  # noqa: E712
                         "failed": int((frame["error"] != "").sum()),
                         "violation_m": outcome.violation_m, "feasible": outcome.feasible,
                         "score": outcome.score})
        return pd.DataFrame(rows)


def compare(linear_buffer: BufferParameters, optimised_buffer: BufferParameters,
            spec: TaperSpec) -> TaperComparison:
    """Both tapers over the envelope at the spec's tolerance, the linear one as the paper's
    model (no spline), the optimised one as given (loaded from its file)."""
    cases = envelope_cases(spec, linear_buffer)
    limit = stroke_limit_m(linear_buffer, spec)
    return TaperComparison(evaluate_envelope(linear_buffer, cases, limit),
                           evaluate_envelope(optimised_buffer, cases, limit))


def load_model(spec: TaperSpec) -> BufferParameters:
    """The spec's parameter file, which must have the linear taper to start from."""
    buffer = load_buffer(spec.params_path)
    if buffer.annulus.taper_profile != "linear":
        raise ParameterError(f"{spec.path}: [model] params = {spec.params_path} has [annulus] "
                             "taper_profile = 'spline'; the search starts from the paper's "
                             "linear taper: give its parameter file")
    return buffer
