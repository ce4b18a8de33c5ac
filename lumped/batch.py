"""Many landings at once: ``simulate_many(buffer, cases)`` -> one row of metrics per case.

The cases are a DataFrame whose columns carry :func:`lumped.integration.simulate`'s keyword
names (``v0``, ``mass``, ``damper``, ``t_end``, ...); the result keeps their order. This module
holds the reference path, one :func:`simulate` per row, and the batched engine, every
supported row integrated by one compiled loop (:mod:`lumped.compiled`, imported only when it
runs): the paper model and the physical model (orifice law, real gas from a table of
nitrogen, compressible oil by a stiff integrator); it gives the same table within the
integrators' tolerance (tests/lumped/test_batch_engine.py). ``engine="auto"`` (the default)
takes the compiled engine for the rows it supports and the reference path for the others (a
calibration, an oil inertance, a spline taper, ``method`` other than the adaptive default,
``locate_peaks=False``); per-landing ``overrides`` of the parameter file are applied first.
"""
from __future__ import annotations

import importlib
import inspect
import math

import numpy as np
import pandas as pd

from lumped.dynamics import SpoolMode, resistant_force_N, touchdown
from lumped.energy import landing_energy_J
from lumped.errors import IntegrationError, LumpedError, ParameterError
from lumped.events import Event
from lumped.integration import (DEFAULT_RTOL, PHYSICAL_RTOL, atol_scale, check_inputs,
                                initial_mode, require_compression, simulate)
from lumped.metrics import (LandingMetrics, ReynoldsMax, compression_work_J, efficiency_bound,
                            efficiency_of_work, is_settled)
from lumped.network import network
from lumped.parameters import BufferParameters
from lumped.passages import PASSAGES
from lumped.plant import Plant, build_plant

CASE_COLUMNS = tuple(name for name in inspect.signature(simulate).parameters
                     if name != "buffer")
"""The columns a case table may carry: simulate's keyword names."""
ERROR_COLUMN = "error"
"""The result column that holds a failed landing's error message ('' when it succeeded)."""


def check_cases(cases: pd.DataFrame) -> None:
    """Raise ParameterError naming the column when ``cases`` carries a name simulate lacks."""
    if not isinstance(cases, pd.DataFrame):
        raise ParameterError(f"cases must be a pandas DataFrame, got {type(cases).__name__}")
    unknown = [c for c in cases.columns if c not in CASE_COLUMNS]
    if unknown:
        raise ParameterError(f"cases column {unknown[0]!r} is not a keyword of simulate; "
                             f"known: {', '.join(CASE_COLUMNS)}")


def case_keywords(row: dict) -> dict:
    """A case row as simulate's keywords: a missing value (NaN, None) leaves the default."""
    out = {}
    for key, value in row.items():
        if value is None or (isinstance(value, float) and math.isnan(value)):
            continue
        out[key] = value.item() if hasattr(value, "item") else value
    return out


def landing_row(buffer: BufferParameters, keywords: dict, keep_errors: bool) -> dict:
    """One landing's metrics as a flat row (``reynolds_max_<passage>``), with ``error``."""
    try:
        metrics = simulate(buffer, **keywords).metrics
    except LumpedError as error:
        if not keep_errors:
            raise
        return {ERROR_COLUMN: str(error)}
    return {**metrics.as_dict(separator="_"), ERROR_COLUMN: ""}


ENGINES = ("auto", "compiled", "reference")
COMPILED_METHODS = ("LSODA", "RK45")
"""The methods a compiled row stands for: the adaptive default (the compiled engine integrates
with its own Dormand-Prince 5(4), which is RK45's, or with compressible oil RODAS, to the row's
rtol)."""


def simulate_many(buffer: BufferParameters, cases: pd.DataFrame,
                  keep_errors: bool = True, engine: str = "auto") -> pd.DataFrame:
    """Simulate every case (one row each) and return their metrics in the cases' order.

    Parameters
    ----------
    buffer : BufferParameters
        From :func:`lumped.load_buffer` (the paper's or the physical parameter file).
    cases : pandas.DataFrame
        One landing per row; columns named as simulate's keywords (``v0`` in m/s, ``mass``
        in kg, ...). A missing value leaves simulate's default.
    keep_errors : bool
        True: a landing that raises a LumpedError keeps its row, with the message in
        ``error`` and NaN metrics. False: the first such error is raised.
    engine : {"auto", "compiled", "reference"}
        "reference": one :func:`simulate` per row. "compiled": every row by the compiled
        batched engine (ParameterError naming the first row it does not support). "auto":
        the compiled engine for the rows it supports, the reference path for the rest.

    Returns
    -------
    pandas.DataFrame
        The flat metrics of :meth:`lumped.metrics.LandingMetrics.as_dict` (separator "_") and
        ``error``, one row per case, with the cases' index.
    """
    check_cases(cases)
    if engine not in ENGINES:
        raise ParameterError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    keywords = [case_keywords(row) for row in cases.to_dict(orient="records")]
    rows: list[dict | None] = [None] * len(keywords)
    batch = []
    for i, kw in enumerate(keywords):
        if engine == "reference":
            continue
        try:
            prepared = prepare_compiled(buffer, kw)
        except LumpedError as error:
            if not keep_errors:
                raise
            rows[i] = {ERROR_COLUMN: str(error)}
            continue
        if isinstance(prepared, str):
            if engine == "compiled":
                raise ParameterError(f"cases row {cases.index[i]}: the compiled engine does "
                                     f"not integrate {prepared}; use engine='auto'")
            continue
        batch.append((i, prepared))
    if batch:
        for (i, _), row in zip(batch, run_compiled([b for _, b in batch], keep_errors)):
            rows[i] = row
    for i, kw in enumerate(keywords):
        if rows[i] is None:
            rows[i] = landing_row(buffer, kw, keep_errors)
    return pd.DataFrame(rows, index=cases.index)


class CompiledCase:
    """One row prepared for the compiled engine: its plant, touchdown state, contact mode,
    and integration settings (SI)."""

    def __init__(self, plant: Plant, v0: float, y0: np.ndarray, mode: str, t_end: float,
                 rtol: float, max_step: float):
        self.plant, self.v0, self.y0, self.mode = plant, v0, y0, mode
        self.t_end, self.rtol, self.max_step = t_end, rtol, max_step


def prepare_compiled(buffer: BufferParameters, keywords: dict) -> CompiledCase | str:
    """The row ready for the compiled engine, or why that engine does not take it (a str).

    Raises
    ------
    ParameterError
        Bad input, as :func:`simulate` raises it.
    """
    kw = {name: parameter.default for name, parameter in inspect.signature(simulate)
          .parameters.items() if name != "buffer"} | keywords
    if kw["calibration"] is not None:
        return "a calibration"
    if not kw["locate_peaks"]:
        return "locate_peaks=False"
    if kw["overrides"]:
        buffer = buffer.with_values(kw["overrides"])   # validated again, as simulate does
    plant = build_plant(buffer, mass_kg=kw["mass"], damper=kw["damper"],
                        fixed_diameter_m=kw["fixed_diameter_m"])
    compiled = importlib.import_module("lumped.compiled")
    reason = compiled.supports(plant)
    if reason:
        return reason
    rtol = kw["rtol"]
    if rtol is None:
        rtol = PHYSICAL_RTOL if plant.is_physical else DEFAULT_RTOL
    check_inputs(kw["v0"], kw["t_end"], kw["method"], rtol)
    if kw["method"] not in COMPILED_METHODS:
        return f"method {kw['method']!r}"
    max_step = kw["max_step"]
    if isinstance(max_step, bool) or not isinstance(max_step, (int, float)) or not max_step > 0:
        raise ParameterError(f"max_step must be a positive number, got {max_step!r}")
    v, vh, loss = touchdown(plant, float(kw["v0"]))
    y0 = np.array([0.0, v, 0.0, vh, loss, *plant.initial_extra()])
    return CompiledCase(plant, float(kw["v0"]), y0, initial_mode(plant, y0),
                        float(kw["t_end"]), float(rtol), float(max_step))


def real_gas_table(plants: list[Plant]) -> np.ndarray:
    """The nitrogen table (:mod:`lumped.gas_table`) that covers every real-gas plant's charge
    from touchdown to past its end of stroke (rigid oil: the gas volume A_eff (l_a0 - x));
    empty when no plant has the real gas."""
    charged = [plant for plant in plants if plant.real_gas is not None]
    if not charged:
        return np.empty(0)
    gas_table = importlib.import_module("lumped.gas_table")
    bounds = gas_table.union_bounds(
        gas_table.charge_bounds(plant.real_gas.mass_kg, plant.gas_volume0_m3,
                                plant.area_m2 * (plant.column_m - plant.stroke_end_m),
                                plant.real_gas.wall_temperature_K, plant.p0_Pa)
        for plant in charged)
    return gas_table.build_table(*bounds)


def run_compiled(cases: list[CompiledCase], keep_errors: bool) -> list[dict]:
    """The metrics rows of ``cases`` integrated by :func:`lumped.compiled.integrate_many`
    (one call per state size: the paper's five states, the real gas's seven)."""
    compiled = importlib.import_module("lumped.compiled")
    codes = {name: code for code, name in enumerate(compiled.MODE_NAMES)}
    out = np.empty((len(cases), compiled.OUT_SIZE))
    for size in sorted({len(c.y0) for c in cases}):
        rows = [i for i, c in enumerate(cases) if len(c.y0) == size]
        group = [cases[i] for i in rows]
        out[rows] = compiled.integrate_many(
            np.array([compiled.parameter_vector(c.plant) for c in group]),
            real_gas_table([c.plant for c in group]), np.array([c.y0 for c in group]),
            np.array([codes[SpoolMode(c.mode).value] for c in group], dtype=np.int64),
            np.array([c.t_end for c in group]), np.array([c.rtol for c in group]),
            np.array([c.max_step for c in group]), *compiled.tableau(),
            atol_scale(group[0].plant))
    rows = []
    for case, result in zip(cases, out):
        try:
            metrics = compiled_metrics(compiled, case, result)
        except LumpedError as error:
            if not keep_errors:
                raise
            rows.append({ERROR_COLUMN: str(error)})
            continue
        rows.append({**metrics.as_dict(separator="_"), ERROR_COLUMN: ""})
    return rows


STATUS_MESSAGES = {-1: "the step size fell below round-off",
                   -2: "spool contact chatters (more than lumped.compiled.MAX_SEGMENTS contact "
                       "changes)",
                   -3: "the state is not finite",
                   -4: "more than lumped.compiled.MAX_STEPS steps",
                   -5: "the split between parallel passages (lumped.split) failed",
                   -6: "the real gas's (density, temperature) left its table (lumped.gas_table:"
                       " the margins of charge_bounds; the engine does not extrapolate)"}


def compiled_metrics(compiled, case: CompiledCase, r: np.ndarray) -> LandingMetrics:
    """One landing's LandingMetrics from its row of :func:`lumped.compiled.integrate_many`
    (the same definitions as :func:`lumped.metrics.compute_metrics`).

    Raises
    ------
    IntegrationError
        The run failed (its status).
    ParameterError
        t_end before the maximum stroke (:func:`lumped.integration.require_compression`).
    """
    c = compiled
    status = int(r[c.STATUS])
    if status < 0:
        method = "RODAS" if case.plant.oil_chambers is not None else "RK45"
        raise IntegrationError(f"integration (compiled {method}) failed at t = "
                               f"{r[c.T_LAST]:.6g} s: {STATUS_MESSAGES[status]}")
    plant = case.plant
    bottomed = status == c.BOTTOMED_OUT
    extra = len(case.y0) - 5
    last = np.concatenate([r[c.X_LAST:c.X_LAST + 5], r[c.X_EXTRA:c.X_EXTRA + extra]])
    found = r[c.MS_FOUND] == 1.0
    require_compression(plant, found, bottomed, last, float(r[c.T_LAST]), case.t_end)
    force_max = float(r[c.FORCE_MAX])
    if found:
        event = Event.from_state(r[c.MS_T], np.concatenate([r[c.MS_X:c.MS_X + 5],
                                                            r[c.MS_EXTRA:c.MS_EXTRA + extra]]))
        stroke_max, t_max = event.stroke_m, event.time_s
        work = compression_work_J(plant, event)
    else:
        # no maximum stroke: bottomed out, or creeping to rest; its largest stroke is its last
        stroke_max, t_max = float(last[0]), float(r[c.T_LAST])
        work = float(r[c.WORK])
    settled = is_settled(plant, last, bottomed)
    nan = float("nan")
    rest = (network(plant, *(float(value) for value in last[:4]),
                    tuple(float(value) for value in last[5:])) if settled else None)
    force_rest = float(resistant_force_N(plant, rest.p_lower_Pa)) if settled else nan
    landing = landing_energy_J(plant.mass_body_kg + plant.mass_spool_kg, case.v0, stroke_max,
                               plant.gravity_m_s2)
    return LandingMetrics(
        stroke_max_m=stroke_max, t_stroke_max_s=t_max,
        stroke_static_m=float(last[0]) if settled else nan,
        force_max_N=force_max, t_force_max_s=float(r[c.T_FORCE_MAX]),
        force_static_N=force_rest,
        p_gas_max_Pa=float(r[c.P_GAS_MAX]), p_lower_max_Pa=float(r[c.P_LOWER_MAX]),
        p_static_Pa=float(rest.p_lower_Pa) if settled else nan,
        overload_max_g=float(r[c.OVERLOAD_MAX]),
        efficiency=efficiency_of_work(work, stroke_max, force_max),
        efficiency_bound=efficiency_bound(plant, case.v0, stroke_max, force_max),
        spool_stroke_max_m=float(r[c.SPOOL_TRAVEL_MAX]),
        spool_speed_max_m_s=float(r[c.SPOOL_SPEED_MAX]),
        reynolds_max=ReynoldsMax(**{name: float(r[i])
                                    for name, i in zip(PASSAGES, c.REYNOLDS_OUT)}),
        energy_residual=float(r[c.ENERGY_RESIDUAL]) / landing,
        bottomed_out=bottomed, final_speed_m_s=abs(float(last[1])), settled=settled)
