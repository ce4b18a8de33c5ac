"""``hpbuffer envelope``: sample the spec, run the landings in batches on dask.distributed,
write the landings, their statistics, Sobol' indices and figures into one staged folder."""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import pandas as pd

from lumped import ParameterError, load_buffer
from lumped.batch import ERROR_COLUMN

from validation.envelope import figures
from validation.envelope.sampling import (input_table, landing_cases, monte_carlo_rows,
                                          saltelli_sample)
from validation.envelope.spec import SI_NAMES, EnvelopeSpec, load_spec
from validation.envelope.statistics import (QUANTILE_METRICS, QUANTILES, Quantile,
                                            quantile_with_interval, sobol_indices,
                                            wilson_proportion)
from validation.io.cluster import check_scheduler, run_batches, split_cases
from validation.io.outputs import check_output_folder, dumps, staged_directory

LANDINGS_FILE = "landings.csv"
SUMMARY_FILE = "summary.json"
SOBOL_FILE = "sobol.csv"
HISTOGRAMS_FILE = "histograms.png"
MAP_FILE = "speed_mass_map.png"


def run(args: argparse.Namespace) -> int:
    buffer = load_buffer(args.params)
    spec = load_spec(args.spec, buffer)
    check_scheduler(args.scheduler)
    for option, value in (("--jobs", args.jobs), ("--batch-size", args.batch_size)):
        if value < 1:
            raise ParameterError(f"{option} must be at least 1, got {value}")
    check_output_folder(args.out, inputs=(args.spec, args.params))
    values, blocks = saltelli_sample(spec.inputs, args.samples, args.seed)
    inputs = input_table(spec, values, blocks)
    cases, derived = landing_cases(spec, buffer, inputs)
    start = time.perf_counter()
    metrics = run_batches(buffer, split_cases(cases, args.batch_size), args.scheduler,
                          args.jobs, progress=not args.no_progress)
    wall = time.perf_counter() - start
    landings = landing_table(spec, inputs, cases, derived, metrics)
    summary, sobol = statistics(spec, landings, args.seed)
    summary.update(landings=len(landings), base_samples=args.samples, seed=args.seed,
                   spec=str(args.spec), params=str(args.params), wall_s=wall,
                   s_per_landing=wall / len(landings))
    with staged_directory(args.out, inputs=(args.spec, args.params)) as tmp:
        landings.to_csv(tmp / LANDINGS_FILE, index=False)
        sobol.to_csv(tmp / SOBOL_FILE, index=False)
        (tmp / SUMMARY_FILE).write_text(dumps(summary) + "\n", encoding="utf-8")
        if not args.no_figures:
            draw(landings[monte_carlo_rows(landings["block"]) & (landings[ERROR_COLUMN] == "")],
                 summary, tmp)
    return report(summary, wall, args.out)


def landing_table(spec: EnvelopeSpec, inputs, cases, derived, metrics) -> pd.DataFrame:
    """One row per landing: block, the sampled inputs, v0 and mass when fixed, the derived
    buffer values, then the metrics and ``error``."""
    table = inputs.copy()
    for name, case in (("landing_speed", "v0"), ("mass", "mass")):
        if name not in spec.names:
            table[SI_NAMES[name]] = cases[case].to_numpy()
    return pd.concat([table, derived, metrics], axis=1).reset_index(drop=True)


def statistics(spec: EnvelopeSpec, landings: pd.DataFrame, seed: int):
    """(summary dict, Sobol' table): bottoming and quantiles over the A and B rows that
    succeeded; Sobol' indices when every landing succeeded."""
    ok = landings[ERROR_COLUMN] == ""
    rows = landings[monte_carlo_rows(landings["block"]) & ok]
    summary = {"inputs": list(spec.names), "confidence": spec.confidence,
               "failed_landings": int((~ok).sum()), "monte_carlo_landings": len(rows)}
    if rows.empty:
        raise ParameterError("every landing of the A and B rows failed (landings.csv not "
                             f"written): first error: {landings[ERROR_COLUMN].iloc[0]}")
    bottomed = rows["bottomed_out"].astype(bool)
    summary["bottoming"] = dataclasses.asdict(wilson_proportion(int(bottomed.sum()), len(rows),
                                                                spec.confidence))
    summary["quantiles"] = {
        metric: {name: dataclasses.asdict(quantile_with_interval(rows[metric].to_numpy(float),
                                                                 p, spec.confidence))
                 for name, p in QUANTILES.items()} for metric in QUANTILE_METRICS}
    sobol = []
    if ok.all():
        for metric in QUANTILE_METRICS:
            try:
                sobol += [dataclasses.asdict(s) for s in sobol_indices(
                    spec.inputs, landings[metric].to_numpy(float), metric, spec.confidence,
                    seed)]
            except ParameterError as error:  # a metric that does not vary: say so, go on
                summary.setdefault("sobol_skipped", {})[metric] = str(error)
    else:
        summary["sobol_skipped"] = {m: "some landings failed (column 'error')"
                                    for m in QUANTILE_METRICS}
    summary["sobol"] = sobol
    return summary, pd.DataFrame(sobol, columns=["output", "input", "first", "first_conf",
                                                 "total", "total_conf"])


def draw(rows: pd.DataFrame, summary: dict, folder: Path) -> None:
    """The histograms, and the speed x mass map when both vary."""
    quantiles = {m: {name: Quantile(**q) for name, q in qs.items()}
                 for m, qs in summary["quantiles"].items()}
    figures.histograms(rows, quantiles, folder / HISTOGRAMS_FILE)
    if {"landing_speed", "mass"} <= set(summary["inputs"]):
        figures.speed_mass_map(rows, folder / MAP_FILE)


def report(summary: dict, wall: float, out: Path) -> int:
    """Print the headline numbers; 1 when some landings failed."""
    b = summary["bottoming"]
    print(f"{summary['landings']} landings in {wall:.1f} s ({1e3 * wall / summary['landings']:.1f}"
          f" ms each); P(bottoming) = {b['probability']:.4g} [{b['low']:.4g}, {b['high']:.4g}] "
          f"({b['count']} of {b['n']} A/B landings, Wilson {100 * b['confidence']:.0f} %)")
    for metric, qs in summary["quantiles"].items():
        print(f"  {metric}: " + "; ".join(
            f"{name} {q['value']:.5g} [{q['low']:.5g}, {q['high']:.5g}]" for name, q in qs.items()))
    for s in summary["sobol"]:
        print(f"  Sobol {s['output']} <- {s['input']}: S1 {s['first']:.3f} +- "
              f"{s['first_conf']:.3f}, ST {s['total']:.3f} +- {s['total_conf']:.3f}")
    print(f"wrote {out}")
    if summary["failed_landings"]:
        print(f"WARNING: {summary['failed_landings']} landings failed (column 'error' of "
              f"{LANDINGS_FILE}); no Sobol' indices", file=sys.stderr)
        return 1
    return 0
