"""Reading the drum study's outputs for the figure and check scripts beside it: the CSV tables a
run or sweep writes next to its .h5 file, and the .h5 file's /results scalars."""
import csv
import sys

import h5py
import numpy as np


def run_stem(run):
    """The path without its .h5, which the tables share."""
    return run[:-3] if run.endswith(".h5") else run


def text(value):
    """An HDF5 string attribute or dataset value as str (h5py gives bytes or str)."""
    return value.decode() if isinstance(value, bytes) else str(value)


def read_csv(path):
    """A table's columns as float arrays; empty cells and "-" (not measured) read as NaN."""
    with open(path) as table:
        rows = list(csv.DictReader(table))
    if not rows:
        return {}
    return {key: np.array([float(r[key]) if r[key] not in ("", "-") else np.nan for r in rows])
            for key in rows[0]}


def read_results(run):
    """The run or sweep file's /results as a dict of floats."""
    with h5py.File(run, "r") as f:
        return {key: float(f["results"][key][()]) for key in f["results"]}


def runs_and_flag(args, flag, allowed, script, usage):
    """The run files among a script's arguments and the value of its one flag (None if not
    given); an unknown flag or no run exits, naming what is allowed."""
    value, runs = None, []
    for arg in args:
        if arg.startswith(flag + "="):
            value = arg.split("=", 1)[1]
        elif arg.startswith("--"):
            sys.exit("%s: unknown flag %s (allowed: %s)" % (script, arg, allowed))
        else:
            runs.append(arg)
    if not runs:
        sys.exit(usage)
    return value, runs
