"""``hpbuffer fit``: recompute the derived parameters and fit the calibrated ones."""
from __future__ import annotations

import argparse
import sys
from importlib.metadata import version

from pathlib import Path

from lumped import load_buffer
from lumped.datafile import (DEFAULT_BUFFER_PATH, PHYSICAL_BUFFER_PATH, update_values,
                             writable_data_file)
from lumped.fit import derive_and_fit, fit_report_path, write_fit_report


def run(args: argparse.Namespace) -> int:
    if args.params is None:
        args.params = PHYSICAL_BUFFER_PATH if args.model == "physical" else DEFAULT_BUFFER_PATH
    if args.write:
        writable_data_file(args.params, "copy it and pass --params COPY")
    buffer = load_buffer(args.params)
    derived, fit = derive_and_fit(buffer, model=args.model)
    print("derived:")
    for (section, key), value in derived.items():
        print(f"  [{section}] {key} = {value:.7g}")
    print(f"fitted ({fit.evaluations} evaluations, cost {fit.cost:.4g}: {fit.message}):")
    for name, value in fit.values.items():
        print(f"  {name} = {value:.7g}")
    print("residuals (in tolerances):")
    for name, value in fit.residuals.items():
        print(f"  {name:45s} {value:+.3f}")
    if args.model == "physical":
        print(f"hole_velocity_over_bernoulli_max (3 m/s): {fit.bernoulli_max:.4f}")
        return _write_physical(args, derived, fit)
    if not fit.acceptable:
        print(f"hpbuffer fit: error: the fit does not reproduce the paper within its "
              f"tolerances ({'; '.join(fit.problems)}){'; nothing written' if args.write else ''}",
              file=sys.stderr)
        return 1
    if args.write:
        _write(args.params, derived, fit)
    return 0


def _write(path: Path, derived: dict, fit) -> None:
    fitted = {key: getattr(getattr(fit.buffer, key[0]), key[1]) for key in fit.fitted}
    update_values(path, {**derived, **fitted})
    report = fit_report_path(path)
    write_fit_report(fit, report, version("hpbuffer"))
    print(f"wrote {path} and {report}")


def _write_physical(args: argparse.Namespace, derived: dict, fit) -> int:
    """The physical fit is written whenever it is physically consistent (no passage faster
    than Bernoulli allows): a target it cannot meet is reported, with its residual, in the
    fit report and here, not hidden by refusing the fit."""
    for problem in fit.problems:
        print(f"not met: {problem}", file=sys.stderr)
    if fit.bernoulli_max > 1.0:
        print("hpbuffer fit: error: a passage runs faster than its Bernoulli speed; nothing "
              "written", file=sys.stderr)
        return 1
    if args.write:
        _write(args.params, derived, fit)
    return 0
