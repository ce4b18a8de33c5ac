"""Run a written orifice wedge case: blockMesh, checkMesh, simpleFoam (and pimpleFoam).

Each application runs as a subprocess in the case folder with OpenFOAM's environment set
(:mod:`flow2d.openfoam.environment`), its output kept in ``log.<application>`` there, and a
timeout. simpleFoam is watched while it runs: once R has settled to the case's tolerance over
the last 10 % of the iterations (``reader.steady_change``) it is sent the signal that makes it
write and stop (``stopAtWriteNowSignal`` in the case's controlDict). If it reaches
``max_iterations`` with R still changing by more than the tolerance (an oscillating steady
solve), pimpleFoam continues from the last iteration for ``flow_through_times`` passages of
the hole (L / V) and R is averaged over the second half of that time.
"""
from __future__ import annotations

import json
import math
import shutil
import subprocess
import time
from pathlib import Path

from flow2d.openfoam.case import OrificeWedgeCase
from flow2d.openfoam.dictionaries import STOP_SIGNAL, control_dict, fv_schemes
from flow2d.openfoam.environment import OpenFOAMError, OpenFOAMInstall, find_openfoam
from flow2d.openfoam.foamfile import write_foam_file
from flow2d.openfoam.reader import (RUN_FILE, OpenFOAMResult, SolveMethod, latest_time,
                                    read_history, read_result, resistance_history,
                                    steady_change)
from flow2d.openfoam.writer import read_case

DEFAULT_TIMEOUT_s = 1800.0
POLL_s = 0.5
DEFAULT_FLOW_THROUGH_TIMES = 40.0
LOG_TAIL_LINES = 15


def run_application(install: OpenFOAMInstall, case_dir: Path, application: str,
                    timeout_s: float) -> float:
    """Run one application to its end; returns its wall time in s.

    Raises
    ------
    OpenFOAMError
        Naming the application and its log, with the log's last lines, if it fails or runs
        past ``timeout_s``.
    """
    process, started, log_path = _start(install, case_dir, application)
    try:
        process.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        _stop(process)
        raise OpenFOAMError(f"{application} ran past its {timeout_s} s timeout; see {log_path}")
    _check_exit(process, application, log_path)
    return time.perf_counter() - started


def _start(install: OpenFOAMInstall, case_dir: Path, application: str):
    log_path = Path(case_dir) / f"log.{application}"
    with open(log_path, "w", encoding="utf-8") as log:
        process = subprocess.Popen([install.executable(application), "-case", str(case_dir)],
                                   cwd=case_dir, env=install.environment(), stdout=log,
                                   stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    return process, time.perf_counter(), log_path


def _stop(process: subprocess.Popen) -> None:
    process.kill()
    process.wait()


def _check_exit(process: subprocess.Popen, application: str, log_path: Path) -> None:
    if process.returncode != 0:
        tail = log_path.read_text(encoding="utf-8", errors="replace").splitlines()[-LOG_TAIL_LINES:]
        raise OpenFOAMError(f"{application} failed (exit status {process.returncode}); see "
                            f"{log_path}:\n" + "\n".join(tail))


def run_steady(install: OpenFOAMInstall, case: OrificeWedgeCase, case_dir: Path,
               timeout_s: float) -> float:
    """simpleFoam until R has settled (then it is told to stop) or max_iterations; wall time."""
    process, started, log_path = _start(install, case_dir, "simpleFoam")
    asked_to_stop = False
    while process.poll() is None:
        if time.perf_counter() - started > timeout_s:
            _stop(process)
            raise OpenFOAMError(f"simpleFoam ran past its {timeout_s} s timeout; see {log_path}")
        time.sleep(POLL_s)
        if not asked_to_stop and _settled(case, case_dir):
            process.send_signal(STOP_SIGNAL)
            asked_to_stop = True
    _check_exit(process, "simpleFoam", log_path)
    return time.perf_counter() - started


def _settled(case: OrificeWedgeCase, case_dir: Path) -> bool:
    try:
        history = read_history(case_dir, "0")
    except OpenFOAMError:  # the monitors' files appear after the first iteration
        return False
    return len(history.time) > 0 and \
        steady_change(resistance_history(case, history)) <= case.resistance_tolerance


def run_time_averaged(install: OpenFOAMInstall, case: OrificeWedgeCase, case_dir: Path,
                      flow_through_times: float, timeout_s: float) -> tuple[float, str]:
    """pimpleFoam from the latest steady iteration; wall time and the start time's name."""
    start = latest_time(case_dir)
    hole_speed = case.flow_rate_m3_s / (math.pi * case.radius_m**2)
    duration = flow_through_times * case.length_m / hole_speed
    h_min = min(b - a for a, b in zip(case.mesh.z_nodes_m, case.mesh.z_nodes_m[1:]))
    # The steady run's time state (deltaT = 1 iteration) would override the time step.
    shutil.rmtree(Path(case_dir) / start / "uniform", ignore_errors=True)
    system = Path(case_dir) / "system"
    write_foam_file(system / "controlDict", "dictionary", control_dict(
        case, "pimpleFoam", float(start) + duration, 0.1 * h_min / hole_speed))
    write_foam_file(system / "fvSchemes", "dictionary", fv_schemes(case, transient=True))
    return run_application(install, case_dir, "pimpleFoam", timeout_s), start


def run_case(case_dir: Path, timeout_s: float = DEFAULT_TIMEOUT_s,
             flow_through_times: float = DEFAULT_FLOW_THROUGH_TIMES,
             install: OpenFOAMInstall | None = None) -> OpenFOAMResult:
    """Mesh, check and solve a case written by ``write_case``; returns its result.

    ``timeout_s`` limits each application. The wall time, the method and (for a
    time-averaged run) its start are recorded in ``hpbuffer_run.json`` beside the logs.
    """
    case_dir = Path(case_dir).resolve()
    case = read_case(case_dir)
    install = install or find_openfoam()
    wall = run_application(install, case_dir, "blockMesh", timeout_s)
    wall += run_application(install, case_dir, "checkMesh", timeout_s)
    _check_mesh_ok(case_dir / "log.checkMesh")
    wall += run_steady(install, case, case_dir, timeout_s)
    record = {"method": SolveMethod.STEADY.value, "openfoam_version": install.version}
    _write_run_record(case_dir, record | {"wall_time_s": wall})
    result = read_result(case_dir)
    if result.converged:
        return result
    pimple_wall, start = run_time_averaged(install, case, case_dir, flow_through_times,
                                           timeout_s)
    record.update(method=SolveMethod.TIME_AVERAGED.value, pimple_start_time=start)
    _write_run_record(case_dir, record | {"wall_time_s": wall + pimple_wall})
    return read_result(case_dir)


def _check_mesh_ok(log_path: Path) -> None:
    if "Mesh OK." not in log_path.read_text(encoding="utf-8", errors="replace"):
        raise OpenFOAMError(f"checkMesh found problems with the mesh; see {log_path}")


def _write_run_record(case_dir: Path, record: dict) -> None:
    (Path(case_dir) / RUN_FILE).write_text(json.dumps(record, indent=1), encoding="utf-8")

