"""Fit the parameters that the paper omits to the results it reports (least squares).

The calibrated entries of the data file (source "calibrated") are fitted with
scipy.optimize.least_squares to the 3 m/s results of Sec. 3.3 and Table 2; every residual is
(model - paper) / tolerance, so a residual of 1 sits on the acceptance tolerance.

The physical model (``model="physical"``: every option of data/buffer_physical.toml on) is
fitted to the same targets with more freedom, openly: the damping holes, the flow hole and the
spool holes (the holes first) and the gas column, which the paper's two reported pairs no
longer fix under the real gas (docs/model.md, "Physical model"); each within the `range` its
entry gives in the data file. A physically consistent fit keeps every
passage's mean velocity below its Bernoulli speed (:func:`lumped.metrics.hole_velocity_over_bernoulli_max`).

Table 2's fixed-damper force (1404.5 kN) is deliberately not a target: with the variable
damper's own numbers it contradicts energy conservation (docs/model.md, "Table 2"), and a fit
to it would bend the model to a contradiction.
"""
from __future__ import annotations

import dataclasses
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from lumped.datafile import read_toml, write_text_atomic
from lumped.derive import effective_area, gas_column_length
from lumped.errors import IntegrationError, ParameterError
from lumped.landings import LandingSpec, load_landings
from lumped.metrics import LandingMetrics, hole_velocity_over_bernoulli_max
from lumped.parameters import BufferParameters
from lumped.passages import LDM_UNIT_COEFFICIENT, LDM_UNIT_SLOPE
from lumped.real_gas import column_length_m
from lumped.reported import load_reported
from lumped.integration import simulate

# (section, key) fitted, with bounds in SI
FITTED = {
    ("inner_holes", "diameter_m"): (0.5e-3, 4e-3),
}
MODELS = ("paper", "physical")
# The physical model's fitted entries, each bounded by its `range` in the data file. The
# variable damper's gap (guide diameter, taper length) stays the paper model's: freed, the fit
# closes the gap to 0.07 mm at d_6 over an 0.18 m taper, where the spool chatters on its seat
# (more than 5000 contact changes by 0.13 s; an IntegrationError, not a landing).
PHYSICAL_FITTED = (
    ("inner_holes", "diameter_m"),
    ("flow_hole", "diameter_m"),
    ("spool_holes", "diameter_m"),
    ("gas", "column_length_m"),
)
BERNOULLI_LIMIT = 1.0
# (landing, metric, relative tolerance) fitted to; landing keys of data/paper_reported.toml
TARGETS = (
    ("landing_3ms_variable", "stroke_max_m", 0.02),
    ("landing_3ms_variable", "t_stroke_max_s", 0.05),
    ("landing_3ms_variable", "force_max_N", 0.03),
    ("landing_3ms_variable", "p_lower_max_Pa", 0.05),
    ("landing_3ms_variable", "p_gas_max_Pa", 0.03),
)


@dataclass(frozen=True)
class FitResult:
    buffer: BufferParameters
    values: dict
    residuals: dict
    cost: float
    evaluations: int
    message: str
    on_bound: tuple[str, ...] = ()
    fitted: tuple[tuple[str, str], ...] = tuple(FITTED)
    bernoulli_max: float = math.nan

    @property
    def problems(self) -> tuple[str, ...]:
        """Why the fit does not reproduce the paper: parameters held by their bound, residuals
        beyond their tolerance, a passage faster than Bernoulli allows (empty when none)."""
        return tuple([f"{name} ends on its bound" for name in self.on_bound]
                     + [f"{name} is {value:+.3g} tolerances off"
                        for name, value in self.residuals.items() if abs(value) > 1.0]
                     + ([f"hole_velocity_over_bernoulli_max = {self.bernoulli_max:.3g} > 1"]
                        if self.bernoulli_max > BERNOULLI_LIMIT else []))

    @property
    def acceptable(self) -> bool:
        """Every residual within its tolerance and no parameter held by its bound."""
        return not self.problems


def landing_metrics(buffer: BufferParameters, landing: LandingSpec,
                    fitted=tuple(FITTED)) -> LandingMetrics:
    """Metrics of one of the paper's landings (its conditions from data/paper_reported.toml);
    a landing that bottoms out reports its :func:`stroke_needed_m` as ``stroke_max_m``."""
    try:
        result = simulate(buffer, **landing.simulate_options())
    except (ParameterError, IntegrationError) as error:
        trial = ", ".join(f"[{s}] {k} = {getattr(getattr(buffer, s), k):.6g}" for s, k in fitted)
        raise type(error)(f"fit: the {landing.reported} landing with the trial {trial} "
                          f"({buffer.path}) fails: {error}; start the fit from a value "
                          "nearer the paper's results") from None
    if not result.bottomed_out:
        return result.metrics
    return dataclasses.replace(result.metrics, stroke_max_m=stroke_needed_m(result))


def stroke_needed_m(result) -> float:
    """The stroke a landing that bottoms out would have needed, in m: the end of stroke plus
    the kinetic energy left there over the buffer's force there, net of the weight,
    s_end + (1/2) M v^2 / (F - W) (infinite if the force does not exceed the weight). It meets
    the end of stroke continuously as the speed left there vanishes, so a fit does not stall on
    the clamped stroke of landings that bottom out."""
    plant, last = result.plant, result.history.iloc[-1]
    mass = plant.mass_body_kg + plant.mass_spool_kg
    net = float(last["force_N"]) - mass * plant.gravity_m_s2
    speed = float(last["velocity_m_s"])
    return float(last["stroke_m"]) + (0.5 * mass * speed * speed / net if net > 0 else math.inf)


def _residuals(buffer: BufferParameters, reported: dict,
               landings: dict[str, LandingSpec], fitted=tuple(FITTED)) -> dict:
    """(model - paper) / (tolerance paper) of every target; ``landings`` by reported table."""
    cache, out = {}, {}
    for landing, metric, tolerance in TARGETS:
        if landing not in cache:
            cache[landing] = landing_metrics(buffer, landings[landing], fitted)
        paper = reported[landing][metric]
        model = getattr(cache[landing], metric)
        out[f"{landing}.{metric}"] = (model - paper) / (tolerance * paper)
    return out


def fit_buffer(buffer: BufferParameters, reported: dict | None = None,
               verbose: int = 0, bounds: dict | None = None) -> FitResult:
    """Least-squares fit of the parameters of ``bounds`` ({(section, key): (low, high)},
    default FITTED) in log space to the TARGETS."""
    reported = reported or load_reported()
    bounds = bounds or FITTED
    landings = {spec.reported: spec for spec in load_landings()}
    keys = list(bounds)
    lower = np.log([bounds[k][0] for k in keys])
    upper = np.log([bounds[k][1] for k in keys])
    start = np.log([getattr(getattr(buffer, s), k) for s, k in keys])
    start = np.clip(start, lower + 1e-9, upper - 1e-9)

    def with_params(z):
        return buffer.with_values({k: float(math.exp(v)) for k, v in zip(keys, z)})

    def fun(z):
        return np.array(list(_residuals(with_params(z), reported, landings, keys).values()))

    solution = least_squares(fun, start, bounds=(lower, upper), x_scale=0.1,
                             diff_step=1e-4, verbose=verbose)
    fitted = with_params(solution.x)
    values = {f"[{s}] {k}": float(math.exp(v)) for (s, k), v in zip(keys, solution.x)}
    on_bound = tuple(f"[{s}] {k}" for (s, k), active in zip(keys, solution.active_mask)
                     if active != 0)
    return FitResult(fitted, values, _residuals(fitted, reported, landings, keys),
                     float(solution.cost), int(solution.nfev), str(solution.message), on_bound,
                     tuple(keys), _bernoulli_max(fitted, landings[TARGETS[0][0]]))


def _bernoulli_max(buffer: BufferParameters, landing: LandingSpec) -> float:
    """hole_velocity_over_bernoulli_max of the physical model's landing (NaN for the paper
    model, whose laminar holes are equivalent resistances, not a description of the flow)."""
    if buffer.is_paper_model:
        return math.nan
    result = simulate(buffer, **landing.simulate_options())
    return hole_velocity_over_bernoulli_max(result.plant, result.history)


def entry_range(path, section: str, key: str) -> tuple[float, float]:
    """The bounds of an entry's ``range = "low-high"`` in the data file ``path``.

    Raises
    ------
    ParameterError
        The entry gives no range, or one that is not two increasing positive numbers.
    """
    entry = read_toml(path, "parameter file").get(section, {}).get(key, {})
    text = str(entry.get("range", ""))
    match = re.fullmatch(r"\s*([0-9.]+(?:[eE][+]?[0-9]+)?)\s*-\s*([0-9.]+(?:[eE][+]?[0-9]+)?)\s*",
                         text)
    if not match or not 0.0 < float(match.group(1)) < float(match.group(2)):
        raise ParameterError(f"{path}: [{section}] {key} gives no range 'low-high' to fit "
                             f"within (got {text!r})")
    return float(match.group(1)), float(match.group(2))


def physical_bounds(buffer: BufferParameters) -> dict:
    """{entry: (low, high)} of PHYSICAL_FITTED from the data file's ranges."""
    return {key: entry_range(buffer.path, *key) for key in PHYSICAL_FITTED}


def fit_report_path(params_path: str | Path) -> Path:
    """The fit report beside a parameter file: ``<stem>_fit.json`` (data/buffer_fit.json,
    data/buffer_physical_fit.json)."""
    params_path = Path(params_path)
    return params_path.with_name(params_path.stem + "_fit.json")


def write_fit_report(result: FitResult, path: Path, version: str) -> None:
    """Store the fitted values and their residuals beside the parameters (JSON)."""
    payload = {
        "description": "hpbuffer fit: least-squares calibration of the omitted parameters",
        "project_version": version,
        "method": "scipy.optimize.least_squares (trf, log-parameters, bounds)",
        "targets": [{"landing": l, "metric": m, "relative_tolerance": t} for l, m, t in TARGETS],
        "values": result.values,
        "residuals_in_tolerances": result.residuals,
        "cost": result.cost,
        "evaluations": result.evaluations,
        "message": result.message,
    }
    if math.isfinite(result.bernoulli_max):   # the physical model's
        payload.update({"hole_velocity_over_bernoulli_max": result.bernoulli_max,
                        "on_bound": list(result.on_bound), "problems": list(result.problems)})
    write_text_atomic(path, json.dumps(payload, indent=2) + "\n")


def derived_values(buffer: BufferParameters, reported: dict) -> dict:
    """The derived entries of the data file, recomputed from the reported results."""
    landing = reported["landing_3ms_variable"]
    return {
        ("cylinders", "effective_area_m2"): effective_area(landing["force_static_N"],
                                                          landing["p_static_Pa"]),
        ("gas", "column_length_m"): gas_column_length(
            buffer.gas.initial_pressure_Pa, buffer.gas.polytropic_index,
            [landing["stroke_max_m"], landing["stroke_static_m"]],
            [landing["p_gas_max_Pa"], landing["p_static_Pa"]]),
    }


def derive_and_fit(buffer: BufferParameters, reported: dict | None = None,
                   verbose: int = 0, model: str = "paper") -> tuple[dict, FitResult]:
    """Recompute the derived entries, then fit the calibrated ones (``model`` "physical": the
    effective area only, then the PHYSICAL_FITTED entries). Returns (derived, fit)."""
    if model not in MODELS:
        raise ParameterError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    reported = reported or load_reported()
    derived = derived_values(buffer, reported)
    if model == "paper":
        return derived, fit_buffer(buffer.with_values(derived), reported, verbose=verbose)
    if buffer.is_paper_model:
        raise ParameterError(f"{buffer.path}: fit --model physical needs a data file with the "
                             "physical model's options on (data/buffer_physical.toml)")
    derived = {key: value for key, value in derived.items() if key[0] == "cylinders"}
    start = buffer.with_values({**derived, **physical_start(buffer.with_values(derived),
                                                            reported)})
    return derived, fit_buffer(start, reported, verbose=verbose,
                               bounds=physical_bounds(start))


def physical_start(buffer: BufferParameters, reported: dict) -> dict:
    """Where the physical fit starts, from the paper's reported numbers and the laws, whatever
    the data file holds: damping holes that alone carry the 3 m/s touchdown flow A_eff v0 at
    the reported largest drop p_lower,max - P0 with C_d = C_du(L/d) of the correlation
    (Bernoulli), and the gas column that the real gas's isentrope gives for the reported
    maximum pair (lumped.real_gas.column_length_m)."""
    landing = reported["landing_3ms_variable"]
    holes, gas = buffer.inner_holes, buffer.gas
    flow = buffer.cylinders.effective_area_m2 * buffer.vehicle.landing_speed_m_s
    speed = math.sqrt(2.0 * (landing["p_lower_max_Pa"] - gas.initial_pressure_Pa)
                      / buffer.oil.density_kg_m3)
    diameter = holes.diameter_m
    for _ in range(STARTING_ITERATIONS):   # C_du depends on L/d: a fixed point, fast
        coefficient = LDM_UNIT_COEFFICIENT - LDM_UNIT_SLOPE * holes.length_m / diameter
        diameter = math.sqrt(4.0 * flow / (math.pi * holes.count * coefficient * speed))
    column = column_length_m(gas.initial_pressure_Pa, gas.wall_temperature_K,
                             landing["stroke_max_m"], landing["p_gas_max_Pa"], "isentrope")
    return {("inner_holes", "diameter_m"): diameter, ("gas", "column_length_m"): column}


STARTING_ITERATIONS = 20
