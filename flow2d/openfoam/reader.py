"""Read a run orifice wedge case: ΔP, R, C_d, Re and the evidence that it converged.

The surfaceFieldValue monitors give, per iteration (or time step), the area-averaged kinematic
pressure of the inlet and outlet and the flux through each; the log gives the residuals. From
them, SI units and the whole (360 degree) orifice:

* Q: the inlet flux times 2 pi / sin(alpha), the wedge's inlet area being Rc^2 sin(alpha) / 2
  of the circle's pi Rc^2 (its faces are planar chords);
* ΔP = rho (p_inlet - p_outlet), R = ΔP / Q;
* C_d = Q / (A sqrt(2 ΔP / rho)), A = pi a^2; Re = rho (Q / A) 2a / mu (hole diameter, mean
  hole velocity).

Convergence: a steady run's R history must have settled: its relative range
(max - min) / |R| over the last 10 % of the iterations (at least ``MIN_WINDOW_ITERATIONS``)
below the case's tolerance. A time-averaged (pimpleFoam) run reports the mean of R over the
second half of its time, and as its change the difference between the means of that window's
two halves, relative.
"""
from __future__ import annotations

import json
import math
import re
import subprocess
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from types import MappingProxyType

import numpy as np

from flow2d.openfoam.case import MONITORS, OrificeWedgeCase
from flow2d.openfoam.environment import OpenFOAMError, OpenFOAMInstall
from flow2d.openfoam.writer import read_case
from lumped.passages import disc_area_m2, hole_reynolds

RUN_FILE = "hpbuffer_run.json"
LAST_FRACTION = 0.1
MIN_WINDOW_ITERATIONS = 100
FLUX_RTOL = 1e-6  # the inlet must carry the case's Q (the inlet values are written to 15 digits)
_SOLVE = re.compile(r"Solving for (\w+), Initial residual = ([-+.\deE]+), "
                    r"Final residual = ([-+.\deE]+)")
_CONTINUITY = re.compile(r"time step continuity errors : sum local = ([-+.\deE]+)")


class SolveMethod(str, Enum):
    """How R was obtained."""

    STEADY = "simpleFoam"
    TIME_AVERAGED = "pimpleFoam-time-average"


@dataclass(frozen=True)
class OpenFOAMResult:
    """Outcome of an orifice wedge run, SI units, for the whole (360 degree) orifice.

    Attributes
    ----------
    case_dir : str
    method : SolveMethod
        ``simpleFoam`` (steady) or ``pimpleFoam-time-average``.
    turbulence : str
    flow_rate_m3_s : float
        Q measured through the inlet.
    dp_Pa : float
        Area-averaged inlet minus outlet pressure.
    resistance_Pa_s_per_m3 : float
        dp_Pa / flow_rate_m3_s.
    discharge_coefficient : float
        Q / (pi a^2 sqrt(2 dp / rho)).
    reynolds : float
        rho V 2a / mu with V = Q / (pi a^2).
    cells : int
    iterations : int
        SIMPLE iterations, plus the time steps of a pimpleFoam run.
    wall_time_s : float
        blockMesh, checkMesh and the solver(s), wall clock.
    initial_residuals, final_residuals : Mapping[str, float]
        Each field's residuals at its last solve (``Ux``, ``Uy``, ``p``, ``k``, ``omega``).
    continuity_error : float
        The last "sum local" continuity error.
    resistance_change : float
        Relative change of R over the convergence window (see the module docstring).
    tolerance : float
        The case's resistance tolerance.
    converged : bool
        resistance_change <= tolerance and the inlet carries Q.
    y_plus : Mapping[str, tuple[float, float, float]]
        (min, max, average) y+ of each wall patch (turbulent runs; empty otherwise).
    """

    case_dir: str
    method: SolveMethod
    turbulence: str
    flow_rate_m3_s: float
    dp_Pa: float
    resistance_Pa_s_per_m3: float
    discharge_coefficient: float
    reynolds: float
    cells: int
    iterations: int
    wall_time_s: float
    initial_residuals: MappingProxyType
    final_residuals: MappingProxyType
    continuity_error: float
    resistance_change: float
    tolerance: float
    converged: bool
    y_plus: MappingProxyType

    def as_dict(self) -> dict:
        """Flat JSON-ready values (mappings as dicts, the method as its name)."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out.update(method=self.method.value, initial_residuals=dict(self.initial_residuals),
                   final_residuals=dict(self.final_residuals),
                   y_plus={k: list(v) for k, v in self.y_plus.items()})
        return out


@dataclass(frozen=True)
class History:
    """Monitored values per iteration or time: ``time`` and the kinematic inlet and outlet
    pressures (m^2/s^2) and fluxes (m^3/s, through the wedge)."""

    time: np.ndarray
    inlet_pressure: np.ndarray
    outlet_pressure: np.ndarray
    inlet_flux: np.ndarray


def _monitor_table(case_dir: Path, name: str, start_time: str) -> np.ndarray:
    path = case_dir / "postProcessing" / name / start_time / "surfaceFieldValue.dat"
    if not path.is_file():
        raise OpenFOAMError(f"no monitor output {path}: the solver did not run or failed (see "
                            f"the log.* files in {case_dir})")
    rows = [line.split() for line in path.read_text(encoding="utf-8").splitlines()
            if line.strip() and not line.startswith("#")]
    rows = [r for r in rows if len(r) == 2]  # a line being written has one column
    return np.array(rows, dtype=float).reshape(-1, 2)


def read_history(case_dir: Path, start_time: str = "0") -> History:
    """The monitors of the run that started at ``start_time`` (0: the steady run)."""
    case_dir = Path(case_dir)
    tables = {name: _monitor_table(case_dir, name, start_time) for name in MONITORS}
    n = min(len(t) for t in tables.values())
    t = {name: table[:n] for name, table in tables.items()}
    return History(t["inlet_pressure"][:, 0], t["inlet_pressure"][:, 1],
                   t["outlet_pressure"][:, 1], t["inlet_flux"][:, 1])


def full_flow_rate_m3_s(case: OrificeWedgeCase, wedge_flux_m3_s) -> np.ndarray:
    """Flow rate of the whole orifice from the wedge's inlet flux (inflow is negative)."""
    return -np.asarray(wedge_flux_m3_s) * 2.0 * math.pi / math.sin(
        math.radians(case.mesh.wedge_angle_deg))


def resistance_history(case: OrificeWedgeCase, history: History) -> np.ndarray:
    """R = rho (p_in - p_out) / Q at each monitored iteration, Pa s/m^3."""
    dp = case.density_kg_m3 * (history.inlet_pressure - history.outlet_pressure)
    return dp / full_flow_rate_m3_s(case, history.inlet_flux)


def steady_change(resistance: np.ndarray) -> float:
    """Relative range of R over the last 10 % of the iterations (at least 100); inf while
    fewer than 100 iterations have run."""
    n = len(resistance)
    window = max(MIN_WINDOW_ITERATIONS, math.ceil(LAST_FRACTION * n))
    if n < window:
        return math.inf
    last = resistance[-window:]
    return float((last.max() - last.min()) / abs(last[-1]))


def time_average(time: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """Mean of ``values`` over the second half of the time span (trapezoidal in time), and the
    relative difference between the means of that window's two halves."""
    t_end, t_start = time[-1], time[0]
    half = t_start + 0.5 * (t_end - t_start)
    three_quarter = t_start + 0.75 * (t_end - t_start)
    mean = _mean_between(time, values, half, t_end)
    first = _mean_between(time, values, half, three_quarter)
    second = _mean_between(time, values, three_quarter, t_end)
    return mean, abs(second - first) / abs(mean)


def _mean_between(time, values, t0: float, t1: float) -> float:
    keep = (time >= t0) & (time <= t1)
    t, v = time[keep], values[keep]
    if len(t) < 2:
        raise OpenFOAMError(f"too few time steps between t = {t0} and {t1} to average")
    return float(np.trapezoid(v, t) / (t[-1] - t[0]))


@dataclass(frozen=True)
class LogSummary:
    """What a solver log says about its last iteration."""

    steps: int
    initial_residuals: MappingProxyType
    final_residuals: MappingProxyType
    continuity_error: float
    execution_time_s: float


def read_log(path: Path) -> LogSummary:
    """Residuals (first solve's initial, last solve's final, per field) and continuity error
    of the last complete iteration of a simpleFoam or pimpleFoam log."""
    path = Path(path)
    if not path.is_file():
        raise OpenFOAMError(f"no solver log {path}")
    blocks = re.split(r"^Time = \S+\s*$", path.read_text(encoding="utf-8", errors="replace"),
                      flags=re.MULTILINE)[1:]
    complete = [b for b in blocks if _CONTINUITY.search(b)]
    if not complete:
        raise OpenFOAMError(f"{path}: no complete iteration (see the log)")
    initial, final = {}, {}
    for field, first, last in _SOLVE.findall(complete[-1]):
        initial.setdefault(field, float(first))
        final[field] = float(last)
    times = re.findall(r"^ExecutionTime = ([.\deE+-]+) s", complete[-1], flags=re.MULTILINE)
    return LogSummary(len(complete), MappingProxyType(initial), MappingProxyType(final),
                      float(_CONTINUITY.findall(complete[-1])[-1]),
                      float(times[-1]) if times else math.nan)


def read_y_plus(case_dir: Path, start_time: str) -> MappingProxyType:
    """(min, max, average) y+ per wall patch at the last write, or empty if not monitored."""
    path = Path(case_dir) / "postProcessing" / "y_plus" / start_time / "yPlus.dat"
    if not path.is_file():
        return MappingProxyType({})
    out = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        parts = line.split()
        if len(parts) == 5 and not line.startswith("#"):
            out[parts[1]] = tuple(float(v) for v in parts[2:])
    return MappingProxyType(out)


def read_run_record(case_dir: Path) -> dict:
    """What the runner recorded (method, pimple start time, wall time), or {} if it did not."""
    path = Path(case_dir) / RUN_FILE
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}


def read_result(case_dir: Path) -> OpenFOAMResult:
    """The result of a run case folder (steady or time-averaged, as the runner recorded).

    Raises
    ------
    OpenFOAMError
        If the monitors or the log are missing, or the inlet does not carry the case's Q.
    """
    case_dir = Path(case_dir)
    case, run = read_case(case_dir), read_run_record(case_dir)
    method = SolveMethod(run.get("method", SolveMethod.STEADY.value))
    steady = read_history(case_dir, "0")
    iterations = len(steady.time)
    if method is SolveMethod.STEADY:
        history, log = steady, read_log(case_dir / "log.simpleFoam")
        resistance = resistance_history(case, history)
        r, change = float(resistance[-1]), steady_change(resistance)
        q = float(full_flow_rate_m3_s(case, history.inlet_flux[-1]))
        start = "0"
    else:
        start = run["pimple_start_time"]
        history, log = read_history(case_dir, start), read_log(case_dir / "log.pimpleFoam")
        r, change = time_average(history.time, resistance_history(case, history))
        q = time_average(history.time, full_flow_rate_m3_s(case, history.inlet_flux))[0]
        iterations += len(history.time)
    _check_flux(case, q, case_dir)
    return _result(case, case_dir, method, r, q, change, iterations, log,
                   run.get("wall_time_s", log.execution_time_s), read_y_plus(case_dir, start))


def _check_flux(case: OrificeWedgeCase, q: float, case_dir: Path) -> None:
    if not math.isclose(q, case.flow_rate_m3_s, rel_tol=FLUX_RTOL):
        raise OpenFOAMError(f"{case_dir}: the inlet carries Q = {q!r} m^3/s, not the case's "
                            f"{case.flow_rate_m3_s!r} (inlet values out of order?)")


def _result(case, case_dir, method, r, q, change, iterations, log, wall_time_s, y_plus):
    dp = r * q
    if not dp > 0.0:
        raise OpenFOAMError(f"{case_dir}: the pressure drop is {dp!r} Pa, not positive")
    diameter = 2.0 * case.radius_m
    cd = q / (disc_area_m2(diameter) * math.sqrt(2.0 * dp / case.density_kg_m3))
    reynolds = hole_reynolds(q, diameter, case.density_kg_m3, case.viscosity_Pa_s)
    return OpenFOAMResult(str(case_dir), method, case.turbulence.value, q, dp, r, cd, reynolds,
                          case.cells, iterations, float(wall_time_s), log.initial_residuals,
                          log.final_residuals, log.continuity_error, change,
                          case.resistance_tolerance, bool(change <= case.resistance_tolerance),
                          y_plus)


def cell_fields(case_dir: Path, names: tuple[str, ...], install: OpenFOAMInstall) -> dict:
    """Cell centres (``z_m``, ``r_m``), volumes (``V_m3``) and the named fields of the latest
    time of a run case (ASCII; ``postProcess -func writeCellCentres / writeCellVolumes``)."""
    case_dir = Path(case_dir)
    last = case_dir / latest_time(case_dir)
    if last.name == "0":
        raise OpenFOAMError(f"{case_dir}: no time folder was written (see log.simpleFoam)")
    for function in ("writeCellCentres", "writeCellVolumes"):
        subprocess.run([install.executable("postProcess"), "-func", function, "-time",
                        last.name], cwd=case_dir, env=install.environment(), check=True,
                       capture_output=True)
    cx, cy, cz, vol = (internal_scalars(last / n) for n in ("Cx", "Cy", "Cz", "V"))
    out = {"z_m": cx, "r_m": np.hypot(cy, cz), "V_m3": vol}
    out.update({name: internal_scalars(last / name) for name in names})
    return out


def internal_scalars(path: Path) -> np.ndarray:
    """The values of a field file's ``internalField nonuniform List<scalar>`` (ASCII)."""
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("internalField"))
    count = int(lines[start + 1])
    return np.array([float(v) for v in lines[start + 3:start + 3 + count]])


def latest_time(case_dir: Path) -> str:
    """Name of the latest time folder (0 if none was written)."""
    names = [p.name for p in Path(case_dir).iterdir() if p.is_dir() and _is_number(p.name)]
    return max(names, key=float, default="0")


def _is_number(name: str) -> bool:
    try:
        float(name)
    except ValueError:
        return False
    return True
