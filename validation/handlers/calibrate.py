"""``hpbuffer calibrate``: the lumped -> flow2d -> calibration -> lumped loop, written to a file."""
from __future__ import annotations

import argparse
import time

from pathlib import Path

from lumped import load_buffer
from lumped.datafile import (DEFAULT_BUFFER_PATH, DEFAULT_CALIBRATION_PATH, PHYSICAL_BUFFER_PATH,
                             writable_data_file)
from lumped.errors import ParameterError

from validation.calibration.factors import calibration_loop
from validation.calibration.inertance import calibrate_inertance
from validation.calibration.physical import physical_loop, write_physical_calibration
from validation.calibration.provenance import implied_buffer_of, write_calibration
from validation.calibration.rans import load_study
from validation.commands.calibrate import PHYSICAL_CALIBRATION_PATH
from validation.io.paths import project_version
from validation.resolution import Resolution


def run(args: argparse.Namespace) -> int:
    if not 0.0 < args.tolerance < 1.0:
        raise ParameterError(f"--tolerance must lie in (0, 1), got {args.tolerance!r}")
    physical = args.model == "physical"
    if args.params is None:
        args.params = PHYSICAL_BUFFER_PATH if physical else DEFAULT_BUFFER_PATH
    if args.out is None:
        args.out = PHYSICAL_CALIBRATION_PATH if physical else DEFAULT_CALIBRATION_PATH
    writable_data_file(args.out, "pass --out FILE")
    start = time.perf_counter()
    buffer = load_buffer(args.params)
    if physical:
        return _run_physical(args, buffer, start)
    loop = calibration_loop(buffer, Resolution.of(args.quick), inertial=args.inertial,
                            tolerance=args.tolerance)
    command = "hpbuffer calibrate" + (" --quick" if args.quick else "") + (
        " --inertial" if args.inertial else "") + (" --inertance" if args.inertance else "")
    path = write_calibration(args.out, loop, buffer, project_version(), command,
                             loop_inertance(buffer, loop), args.inertance)
    state = "converged" if loop.converged else "NOT converged"
    passes = len(loop.passes) - 1
    print(f"{state} after {passes} pass{'' if passes == 1 else 'es'} "
          f"({time.perf_counter() - start:.1f} s); wrote {path}")
    return 0 if loop.converged else 1


def _run_physical(args, buffer, start) -> int:
    """``--model physical``: the C_d(Re) tables and their loop (validation.calibration.physical)."""
    if buffer.passages.law != "orifice":
        raise ParameterError(f"--model physical calibrates the orifice law; {args.params} has "
                             f"[passages] law = {buffer.passages.law!r} (use "
                             "data/buffer_physical.toml)")
    if args.inertial or args.inertance:
        raise ParameterError("--inertial and --inertance belong to the paper model's "
                             "calibration, not to --model physical")
    none = str(args.rans_study) == "none"
    study = None if none else load_study(args.rans_study)
    loop = physical_loop(buffer, study, args.tolerance, args.quick)
    for passage in loop.passages:
        flagged = sorted({s for s in passage.sources})
        print(f"{passage.passage}: {len(passage.reynolds)} points, Re "
              f"{passage.reynolds[0]:g}-{passage.reynolds[-1]:g}, sources {', '.join(flagged)}")
    command = ("hpbuffer calibrate --model physical" + (" --quick" if args.quick else "")
               + (" --rans-study none" if none else ""))
    path = write_physical_calibration(args.out, loop, buffer, study,
                                      None if none else Path(args.rans_study),
                                      project_version(), command)
    state = "converged" if loop.converged else "NOT converged"
    passes = len(loop.passes) - 1
    print(f"{state} after {passes} pass{'' if passes == 1 else 'es'} "
          f"({time.perf_counter() - start:.1f} s); wrote {path}")
    return 0 if loop.converged else 1


def loop_inertance(buffer, loop):
    """The oil inertance fitted to the transient CFD of a damping hole through the calibrated
    landing's maximum compression (the transient mesh of the loop's resolution)."""
    fit = calibrate_inertance(buffer, implied_buffer_of(buffer, loop), loop.landing,
                              loop.resolution.transient.hole_cells_per_radius)
    print(f"oil inertance: c = {fit.factor:.4f} (rho L / A multiple) fitted over "
          f"{fit.window_s[0]:.6f}-{fit.window_s[1]:.6f} s, check at t_max = "
          f"{fit.check_time_s:.6f} s")
    return fit
