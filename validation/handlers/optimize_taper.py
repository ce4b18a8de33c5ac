"""``hpbuffer optimize-taper``: search the taper, write the parameter file, compare with the
paper's linear taper (tables, figure)."""
from __future__ import annotations

import argparse
import multiprocessing
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm import tqdm

from lumped import LumpedError, ParameterError, load_buffer, simulate
from lumped.calibration import toml_value
from lumped.datafile import shown_path, with_section_entries
from lumped.plant import bore_radius, build_plant

from validation.io.outputs import check_output_folder, dumps, staged_directory
from validation.report.plots.taper import taper_figure
from validation.studies.taper_design import (TaperComparison, TaperSearch, TaperSpec, compare,
                                             envelope_cases, load_model, load_spec,
                                             population_size, search_taper, stroke_limit_m)

FIGURE_SPEEDS_M_S = (3.0, 5.0)
BORE_SAMPLES = 201


def run(args: argparse.Namespace) -> int:
    spec = load_spec(args.spec, args.seed)
    buffer = load_model(spec)
    if args.jobs < 1:
        raise ParameterError(f"--jobs must be at least 1, got {args.jobs}")
    inputs = (args.spec, spec.params_path)
    check_output_folder(args.out, inputs)   # before the search, not after it
    _print_plan(spec, len(envelope_cases(spec, buffer)), args.jobs)
    progress = not args.no_progress
    search = _search(buffer, spec, args.jobs, progress)
    with staged_directory(args.out, inputs) as tmp:
        comparison = write_outputs(tmp, buffer, search, spec, progress)
    table = comparison.table()
    _print_tables(table, comparison.summary())
    _warn_failed(table)
    rtol = "" if spec.rtol is None else f" --rtol {spec.rtol:g}"
    print(f"wrote {args.out} (taper.toml: hpbuffer simulate --params {args.out}/taper.toml"
          f"{rtol})")
    if not comparison.optimised.feasible:
        print("WARNING: no taper found meets the constraints over this envelope (summary.csv: "
              "violation_m); raise [search] generations or popsize, or narrow the envelope",
              file=sys.stderr)
        return 1
    return 0


def _print_plan(spec: TaperSpec, landings: int, jobs: int) -> None:
    members = population_size(spec)
    print(f"optimize-taper: {landings} landings per taper ({spec.points}, v0 "
          f"{spec.v0_range_m_s[0]:g}-{spec.v0_range_m_s[1]:g} m/s, mass "
          f"{spec.mass_range_kg[0]:g}-{spec.mass_range_kg[1]:g} kg), {spec.knots} knots, "
          f"differential evolution of {members} members over {spec.generations} generations "
          f"(at most {members * (spec.generations + 1)} tapers), seed {spec.seed}, "
          f"{jobs} job(s)", flush=True)


def write_outputs(folder: Path, buffer, search: TaperSearch, spec: TaperSpec,
                  progress: bool) -> TaperComparison:
    """Write the parameter file, land both tapers again from it, write the tables, the
    figure and summary.json into ``folder``; returns the comparison."""
    (folder / "taper.toml").write_text(parameter_text(buffer, search, spec), encoding="utf-8")
    optimised = load_buffer(folder / "taper.toml")   # what simulate --params reads
    _stage(f"both tapers over the envelope's {len(envelope_cases(spec, buffer))} landings "
           "again", progress)
    comparison = compare(buffer, optimised, spec)
    summary = comparison.summary()
    comparison.table().to_csv(folder / "comparison.csv", index=False)
    summary.to_csv(folder / "summary.csv", index=False)
    bores = bore_table(buffer, optimised)
    bores.to_csv(folder / "bore.csv", index=False)
    _knot_table(buffer, search).to_csv(folder / "knots.csv", index=False)
    search.trace.to_csv(folder / "search.csv", index=False)
    _stage("the figure's landings (" + ", ".join(f"{v:g}" for v in FIGURE_SPEEDS_M_S)
           + " m/s, both tapers)", progress)
    taper_figure(figure_histories(buffer, optimised, spec), bores,
                 stroke_limit_m(buffer, spec), folder / "taper.png")
    (folder / "summary.json").write_text(dumps(_summary_json(spec, search, summary)) + "\n")
    return comparison


def _stage(text: str, progress: bool) -> None:
    if progress:
        print(f"  {text} ...", file=sys.stderr, flush=True)


def _search(buffer, spec: TaperSpec, jobs: int, progress: bool) -> TaperSearch:
    total = population_size(spec) * (spec.generations + 1)
    bar = tqdm(total=total, unit="taper", disable=not progress, file=sys.stderr)

    def report(row):
        bar.write(f"  generation {row['generation']}: best score {row['best_score']:.4g} "
                  f"after {row['evaluations']} tapers, {row['elapsed_s']:.0f} s",
                  file=sys.stderr)
    with population_mapper(jobs, bar) as mapper:
        search = search_taper(buffer, spec, mapper=mapper, report=report)
    bar.close()
    return search


@contextmanager
def population_mapper(jobs: int, bar):
    """A map over a population that advances ``bar``: in this process, or in a pool of
    ``jobs`` worker processes (terminated on the way out, Ctrl-C included)."""
    if jobs == 1:
        def serial(func, iterable):
            for item in iterable:
                yield func(item)
                bar.update()
        yield serial
        return
    with multiprocessing.Pool(jobs) as pool:
        def parallel(func, iterable):
            for score in pool.imap(func, list(iterable)):
                yield score
                bar.update()
        yield parallel


def parameter_text(buffer, search: TaperSearch, spec: TaperSpec) -> str:
    """The spec's parameter file with the optimised taper in [annulus], each entry with its
    provenance; the rest as it was."""
    source = Path(buffer.path)
    command = f"hpbuffer optimize-taper --spec {shown_path(spec.path)} --seed {spec.seed}"
    envelope = (f"v0 {spec.v0_range_m_s[0]:g}-{spec.v0_range_m_s[1]:g} m/s x mass "
                f"{spec.mass_range_kg[0]:g}-{spec.mass_range_kg[1]:g} kg ({spec.points})")
    tolerance = "the model's default rtol" if spec.rtol is None else f"rtol {spec.rtol:g}"
    fit = (f"{command}: differential evolution (popsize {spec.popsize}, {spec.generations} "
           f"generations, {search.evaluations} tapers) of the worst overload over {envelope} "
           f"at {tolerance} "
           f"with no bottoming and stroke <= stroke_end_m - {spec.stroke_margin_m:g} m; score "
           f"{search.score:.5g} against the linear taper's {search.linear_score:.5g} "
           "(docs/taper.md: a score above 1000 is a violation)")
    entries = {
        "taper_profile": ("spline", "assumed", "why", "the bore profile d(x) optimised by "
                          "hpbuffer optimize-taper (docs/taper.md) in place of the paper's "
                          "linear taper"),
        "taper_knot_stroke_m": (list(search.strokes_m), "derived", "relation",
                                f"{spec.knots} knots equally spaced over [annulus] "
                                "taper_length_m"),
        "taper_knot_diameter_m": (list(search.diameters_m), "calibrated", "fit", fit),
    }
    lines = {key: f"{key} = {{ value = {toml_value(value)}, source = {toml_value(kind)}, "
                  f"{note} = {toml_value(text)} }}"
             for key, (value, kind, note, text) in entries.items()}
    header = (f"# Written by {command} from {shown_path(source)}: the [annulus] taper_* entries "
              "are the\n# optimised bore profile (docs/taper.md), the rest is that file's.\n")
    return header + with_section_entries(source.read_text(encoding="utf-8"), "annulus", lines,
                                         str(source))


def bore_table(linear, optimised) -> pd.DataFrame:
    """d(x) of both tapers over [0, stroke_end_m], m."""
    x = np.linspace(0.0, linear.cylinders.stroke_end_m, BORE_SAMPLES)
    plants = {"linear": build_plant(linear), "optimised": build_plant(optimised)}
    frame = pd.DataFrame({"stroke_m": x})
    for name, plant in plants.items():
        frame[f"{name}_diameter_m"] = [2.0 * bore_radius(plant, xi) for xi in x]
    return frame


def _knot_table(buffer, search: TaperSearch) -> pd.DataFrame:
    """The knots: stroke, the linear taper's diameter there, the optimised one, the fraction."""
    plant = build_plant(buffer)
    linear = [2.0 * bore_radius(plant, x) for x in search.strokes_m]
    return pd.DataFrame({"stroke_m": search.strokes_m, "linear_diameter_m": linear,
                         "optimised_diameter_m": search.diameters_m,
                         "fraction": search.fractions})


def figure_histories(linear, optimised, spec: TaperSpec) -> dict:
    """{(taper, v0): history} at FIGURE_SPEEDS_M_S, the data file's vehicle mass and the spec's
    t_end and tolerance; a landing that fails is left out with a warning."""
    histories = {}
    for name, buffer in (("linear", linear), ("optimised", optimised)):
        for v0 in FIGURE_SPEEDS_M_S:
            try:
                histories[(name, v0)] = simulate(buffer, v0=v0, t_end=spec.t_end_s,
                                                 rtol=spec.rtol).history
            except LumpedError as error:
                print(f"WARNING: the figure leaves out the {name} taper's {v0:g} m/s landing: "
                      f"{error}", file=sys.stderr)
    return histories


def _summary_json(spec: TaperSpec, search: TaperSearch, summary: pd.DataFrame) -> dict:
    return {"spec": shown_path(spec.path), "params": shown_path(spec.params_path),
            "seed": spec.seed, "rtol": spec.rtol, "t_end_s": spec.t_end_s,
            "knot_stroke_m": list(search.strokes_m),
            "knot_diameter_m": list(search.diameters_m), "search_score": search.score,
            "search_linear_score": search.linear_score, "evaluations": search.evaluations,
            "message": search.message, "comparison": summary.to_dict(orient="records")}


def _print_tables(table: pd.DataFrame, summary: pd.DataFrame) -> None:
    print(f"{'v0 m/s':>7s} {'mass kg':>8s} | {'linear: stroke m':>16s} {'overload g':>10s} "
          f"{'bottom':>6s} | {'optimised: stroke m':>19s} {'overload g':>10s} {'bottom':>6s}")
    for row in table.to_dict(orient="records"):
        print(f"{row['v0_m_s']:7.3g} {row['mass_kg']:8.0f} | {row['linear_stroke_max_m']:16.4f} "
              f"{row['linear_overload_max_g']:10.3f} {_yes(row['linear_bottomed_out']):>6s} | "
              f"{row['optimised_stroke_max_m']:19.4f} {row['optimised_overload_max_g']:10.3f} "
              f"{_yes(row['optimised_bottomed_out']):>6s}")
    for row in summary.to_dict(orient="records"):
        print(f"{row['taper']:>9s}: worst overload {row['worst_overload_g']:.3f} g, largest "
              f"stroke {row['stroke_max_m']:.4f} m (allowed {row['stroke_limit_m']:.4f} m), "
              f"{row['bottomed']} bottomed, {row['failed']} failed, "
              f"{'feasible' if row['feasible'] else 'violates the constraints'}")


def _warn_failed(table: pd.DataFrame) -> None:
    for taper in ("linear", "optimised"):
        failed = table[table[f"{taper}_error"].fillna("") != ""]
        if len(failed):
            first = failed.iloc[0]
            print(f"WARNING: {len(failed)} landings of the {taper} taper failed (comparison.csv: "
                  f"{taper}_error), first at v0 = {first['v0_m_s']:g} m/s, mass = "
                  f"{first['mass_kg']:g} kg: {first[f'{taper}_error']}", file=sys.stderr)


def _yes(value) -> str:
    return "yes" if value is True or value == 1.0 else "no"
