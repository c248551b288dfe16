#!/usr/bin/python3
"""Thesis App. C.1 sweeps (Fig. C.1(b)-(d)): theta_r of the column collapse against one contact
parameter, the others at the thesis's values, several seeds per point; a CSV table and a figure
with the measured 13.87 deg +- 0.576 deg band.

    bazel run //studies/appC_calibration:column_collapse_sweep -- \
        --parameter=rolling_friction --values=0.01,0.03,0.07,0.12,0.2 --seeds=1,2 \
        [--config=studies/appC_calibration/configs/column_collapse_paper.pbtxt] [--jobs=2]

parameter: rolling_friction (mu_r, Fig. C.1(d)), sliding_friction (mu_p, Fig. C.1(b)) or
restitution (e, Fig. C.1(c)), each a field of the config's `default_pair`; or any numeric field
as a --set path (e.g. particles[0].sizes.standard_deviation_m).
--set=path=value,... fixes other fields for every point (e.g. the restitution sweep at
--set=contact.default_pair.rolling_friction=0). Each value is validated by the study binary
before any run. Every point is a full run of the column_collapse study binary (its own
observables, so the table is what the study itself reports); runs whose result file exists are
not repeated. Cost per run: see the study README (ci ~15 s, paper ~12 core-minutes).
"""
import argparse
import concurrent.futures
import csv
import math
import os
import re
import subprocess
import sys

# The thesis's three sweeps by short name: field of default_pair -> (symbol, thesis figure,
# allowed (low, high], axis label). Any other parameter is a --set path, ranged by the engine.
PARAMETERS = {
    "rolling_friction": ("mu_r", "C.1(d)", (0.0, 1.0), r"$\mu_r$"),
    "sliding_friction": ("mu_p", "C.1(b)", (0.0, 2.0), r"$\mu_p$"),
    "restitution": ("e", "C.1(c)", (0.0, 1.0), r"$e$"),
}
MEASURED_DEG, MEASURED_SD_DEG = 13.87, 0.576  # thesis App. C.1, 50 repeats


def fail(message):
    sys.stderr.write("column_collapse_sweep: %s\n" % message)
    sys.exit(2)


def field_path(parameter):
    """A short name is a field of the config's default_pair; anything else is already a path."""
    return "contact.default_pair." + parameter if parameter in PARAMETERS else parameter


def file_stem(parameter):
    """The parameter as a file-name part: a path's brackets and dots become underscores."""
    return re.sub(r"[^A-Za-z0-9_-]+", "_", parameter).strip("_")


def overrides(parameter, value, seed, output_path, fixed=()):
    """The study binary's --set for one point: the fixed overrides, then the swept value, seed
    and output (a later one wins on the same field). The config is parsed and changed by the
    engine (granular/sim/study_override.h), so its layout does not matter and the run file keeps
    the config that ran."""
    return "--set=" + ",".join(list(fixed) + ["%s=%.10g" % (field_path(parameter), value),
                                              "seed=%d" % seed, "output.path=%s" % output_path])


def check_value(binary, config_path, parameter, value, fixed):
    """The engine's verdict on one swept value (its range checks, the path's existence): None
    when valid, else its error line."""
    done = subprocess.run([binary, "--config=" + config_path, "--validate_only",
                           overrides(parameter, value, 1, "validate.h5", fixed)],
                          capture_output=True, text=True)
    if done.returncode == 0:
        return None
    lines = [line.strip() for line in (done.stderr + done.stdout).splitlines() if line.strip()]
    return lines[-1] if lines else "exit %d" % done.returncode


def read_results(log_path):
    """name -> value from the study's summary lines ('  name   value')."""
    values = {}
    with open(log_path) as log:
        for line in log:
            match = re.match(r"^\s{2}([a-z_0-9]+)\s+([-+0-9.eE]+|nan|inf)\s*$", line)
            if match:
                values[match.group(1)] = float(match.group(2))
    return values


def mean_of(runs, key):
    """Mean of `key` over the runs that report it (NaN if any run lacks it, or none ran)."""
    if not runs or any(key not in r for r in runs):
        return float("nan")
    return sum(r[key] for r in runs) / len(runs)


def summarize(values, results):
    """One row per swept value, in increasing order (the figure joins them), from (value, seed,
    results) triples: runs, mean and sample sd of theta_r, mean pile height, failed runs, and the
    mean theta_r of the flanks' halves."""
    rows = []
    for value in sorted(set(values)):
        good = [r for v, s, r in results if v == value and "error" not in r]
        angles = [r["angle_of_repose_deg"] for r in good]
        mean = mean_of(good, "angle_of_repose_deg")
        sd = (math.sqrt(sum((a - mean) ** 2 for a in angles) / (len(angles) - 1))
              if len(angles) > 1 else float("nan"))
        rows.append({
            "value": value, "runs": len(angles), "mean": mean, "sd": sd,
            "height": mean_of(good, "pile_height_m"),
            "failed": sum(1 for v, s, r in results if v == value and "error" in r),
            "lower_half": mean_of(good, "angle_of_repose_lower_half_deg"),
            "upper_half": mean_of(good, "angle_of_repose_upper_half_deg"),
        })
    return rows


def run_point(binary, work_dir, config_path, parameter, value, seed, fixed=()):
    stem = "%s_%g_seed%d" % (file_stem(parameter), value, seed)
    log_path = os.path.join(work_dir, stem + ".log")
    if os.path.exists(log_path):
        values = read_results(log_path)
        if "angle_of_repose_deg" in values:
            return value, seed, values
    with open(log_path + ".tmp", "w") as log:
        status = subprocess.call([binary, "--config=" + config_path,
                                  overrides(parameter, value, seed, stem + ".h5", fixed),
                                  "--output_dir=" + work_dir, "--threads=1"],
                                 stdout=log, stderr=subprocess.STDOUT)
    if status != 0:
        # A failed run (e.g. a bead rolling out of the domain at low mu_r) is a result of the
        # sweep, not a reason to lose the others: it is counted and its error printed.
        with open(log_path + ".tmp") as log:
            lines = [line.strip() for line in log if line.strip()]
        return value, seed, {"error": lines[-1] if lines else "exit %d" % status}
    os.replace(log_path + ".tmp", log_path)
    return value, seed, read_results(log_path)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    workspace = os.environ.get("BUILD_WORKSPACE_DIRECTORY", os.getcwd())
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--parameter", required=True,
                        help="%s, or a --set field path" % ", ".join(sorted(PARAMETERS)))
    parser.add_argument("--values", required=True, help="comma-separated values")
    parser.add_argument("--set", action="append", default=[], dest="fixed",
                        help="path=value,... held fixed at every point (may be repeated)")
    parser.add_argument("--seeds", default="1", help="comma-separated seeds (default 1)")
    parser.add_argument("--config",
                        default="studies/appC_calibration/configs/column_collapse_paper.pbtxt")
    parser.add_argument("--output_dir", default="out/appC_calibration/sweep")
    parser.add_argument("--binary", default=os.path.join(here, "column_collapse"))
    parser.add_argument("--jobs", type=int, default=1, help="runs side by side (one thread each)")
    args = parser.parse_args()

    symbol, figure, (low, high), axis_label = PARAMETERS.get(
        args.parameter, (args.parameter, None, (-math.inf, math.inf), args.parameter))
    fixed = [item for given in args.fixed for item in given.split(",") if item]
    try:
        values = [float(v) for v in args.values.split(",")]
        seeds = [int(s) for s in args.seeds.split(",")]
    except ValueError as error:
        fail("--values / --seeds: %s" % error)
    for value in values:
        if not low < value <= high:
            fail("--values: %s = %g outside (%g, %g]" % (args.parameter, value, low, high))
    if args.jobs < 1:
        fail("--jobs: %d, need >= 1" % args.jobs)
    config_path = os.path.join(workspace, args.config)
    work_dir = os.path.join(workspace, args.output_dir)
    if not os.path.isfile(config_path):
        fail("--config: no file %s" % config_path)
    for value in values:
        error = check_value(args.binary, config_path, args.parameter, value, fixed)
        if error is not None:
            fail("--values: %s = %g refused by the study: %s" % (field_path(args.parameter),
                                                                  value, error))
    os.makedirs(work_dir, exist_ok=True)

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_point, args.binary, work_dir, config_path, args.parameter, v, s,
                               fixed)
                   for v in values for s in seeds]
        results = [f.result() for f in futures]

    table_path = os.path.join(work_dir, "%s_sweep.csv" % file_stem(args.parameter))
    for value, seed, r in results:
        if "error" in r:
            print("%s = %g seed %d failed: %s" % (args.parameter, value, seed, r["error"]))
    rows = summarize(values, results)
    with open(table_path + ".tmp", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow([args.parameter, "runs", "theta_r_deg", "theta_r_sd_deg", "pile_height_m",
                         "failed_runs", "theta_r_lower_half_deg", "theta_r_upper_half_deg"])
        for row in rows:
            writer.writerow(["%g" % row["value"], row["runs"], "%.3f" % row["mean"],
                             "%.3f" % row["sd"], "%.5g" % row["height"], row["failed"],
                             "%.3f" % row["lower_half"], "%.3f" % row["upper_half"]])
    os.replace(table_path + ".tmp", table_path)

    print("%stheta_r against %s (%s%s), measured %.2f +- %.3f deg" %
          ("thesis Fig. %s: " % figure if figure else "", symbol, os.path.basename(args.config),
           " with --set=" + ",".join(fixed) if fixed else "", MEASURED_DEG, MEASURED_SD_DEG))
    width = max(10, len(symbol))  # a field path is longer than a symbol
    print("%*s %5s %12s %10s %7s %11s %11s" % (width, symbol, "runs", "theta_r_deg", "sd_deg",
                                                 "failed", "lower_half", "upper_half"))
    for row in rows:
        print("%*g %5d %12.2f %10.2f %7d %11.2f %11.2f" % (
            width, row["value"], row["runs"], row["mean"], row["sd"], row["failed"],
            row["lower_half"], row["upper_half"]))
    print("wrote %s" % table_path)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing (python3-matplotlib): no figure")
        return
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    ax.axhspan(MEASURED_DEG - MEASURED_SD_DEG, MEASURED_DEG + MEASURED_SD_DEG, color="0.85",
               label="experiment (thesis App. C.1)")
    ax.axhline(MEASURED_DEG, color="0.5", lw=1)
    measured = [r for r in rows if r["runs"] > 0]
    ax.errorbar([r["value"] for r in measured], [r["mean"] for r in measured],
                yerr=[0 if math.isnan(r["sd"]) else r["sd"] for r in measured], fmt="o-",
                color="C0", capsize=3, label="this engine, flank 20-80 %")
    halves = [r for r in measured if not math.isnan(r["upper_half"])]
    if halves:
        ax.plot([r["value"] for r in halves], [r["upper_half"] for r in halves], "^--", color="C1",
                label="upper half of the flank (50-90 %)")
        ax.plot([r["value"] for r in halves], [r["lower_half"] for r in halves], "v--", color="C2",
                label="lower half (20-50 %)")
    ax.set_xlabel(axis_label)
    ax.set_ylabel(r"$\theta_r$ [deg]")
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    figure_path = os.path.join(work_dir, "%s_sweep.png" % file_stem(args.parameter))
    fig.savefig(figure_path + ".tmp.png", dpi=150)
    os.replace(figure_path + ".tmp.png", figure_path)
    print("wrote %s" % figure_path)


if __name__ == "__main__":
    main()
