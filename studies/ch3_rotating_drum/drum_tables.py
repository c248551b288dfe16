"""Reading the drum study's outputs for the figure and check scripts beside it: the CSV tables a
run or sweep writes next to its .h5 file, the .h5 file's /results scalars, and the run's config
(protobuf text format, as /metadata/config_text keeps it)."""
import csv
import glob
import math
import os
import re
import sys

import h5py
import numpy as np


def run_stem(run):
    """The path without its .h5, which the tables share."""
    return run[:-3] if run.endswith(".h5") else run


BLOCK_NAME = re.compile(r"(?P<stem>.+)_b(?P<block>\d+)of(?P<blocks>\d+)\.h5$")


def kept_blocks(record):
    """The block re-analyses kept for a lite record (lite_records/blocks/<stem>_b<k>of<n>.h5,
    written by `drum_reanalyse --sampling_block=k/n` from the same run file), as
    {n: [block k = 1..n paths]}; {} when none are kept."""
    directory, name = os.path.split(run_stem(record))
    families = {}
    for path in sorted(glob.glob(os.path.join(directory, "blocks", name + "_b*of*.h5"))):
        match = BLOCK_NAME.match(os.path.basename(path))
        if match and match.group("stem") == name:
            families.setdefault(int(match.group("blocks")), []).append(
                (int(match.group("block")), path))
    return {n: [path for _, path in sorted(members)] for n, members in sorted(families.items())}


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


def runs_and_flags(args, flags, allowed, script, usage):
    """The run files among a script's arguments and {flag: value} for the flags given (each of
    `flags`, as "--name"); an unknown flag or no run exits, naming what is allowed."""
    values, runs = {}, []
    for arg in args:
        name = arg.split("=", 1)[0]
        if name in flags and "=" in arg:
            values[name] = arg.split("=", 1)[1]
        elif arg.startswith("--"):
            sys.exit("%s: unknown flag %s (allowed: %s)" % (script, arg, allowed))
        else:
            runs.append(arg)
    if not runs:
        sys.exit(usage)
    return values, runs


def runs_and_flag(args, flag, allowed, script, usage):
    """runs_and_flags for a script with one flag: its value (None if not given) and the runs."""
    values, runs = runs_and_flags(args, (flag,), allowed, script, usage)
    return values.get(flag), runs


def positive_number(text, script, flag, allowed):
    """A flag's value as a finite float > 0; anything else exits naming the script, the flag,
    the value given and `allowed` (the allowed range in words)."""
    try:
        number = float(text)
    except ValueError:
        number = float("nan")
    if not (number > 0.0 and math.isfinite(number)):
        sys.exit("%s: %s=%s: allowed is %s" % (script, flag, text, allowed))
    return number


_TEXT_FORMAT_TOKEN = re.compile(
    r'\s+|#[^\n]*|"(?:[^"\\]|\\.)*"|[{}<>:;,\[\]]|[A-Za-z_][A-Za-z0-9_.]*|[-+]?[0-9.][0-9.eE+-]*')

_ESCAPES = {"n": "\n", "t": "\t", "r": "\r"}


def _text_format_tokens(config):
    tokens, at = [], 0
    while at < len(config):
        found = _TEXT_FORMAT_TOKEN.match(config, at)
        if not found:
            raise ValueError("config text: cannot read %r at character %d"
                             % (config[at:at + 20], at))
        token = found.group(0)
        if not (token.isspace() or token.startswith("#")):
            tokens.append((token, at))
        at = found.end()
    return tokens


def read_text_format(config):
    """A protobuf text-format message as a dict from field name to the list of its values (a
    repeated field has several): a nested message is such a dict, a quoted string a str, a
    number a float, an enum or bool its word. Layout and comments do not matter, so a config
    reads the same however it was written; the field names are not checked against the schema
    (the engine has done that before the run)."""
    tokens = _text_format_tokens(config)
    position = [0]

    def peek():
        return tokens[position[0]][0] if position[0] < len(tokens) else None

    def take():
        if position[0] >= len(tokens):
            raise ValueError("config text: ends inside a message")
        position[0] += 1
        return tokens[position[0] - 1]

    def scalar(token, at):
        if token.startswith('"'):
            return re.sub(r"\\(.)", lambda escape: _ESCAPES.get(escape.group(1), escape.group(1)),
                          token[1:-1])
        if token[0].isdigit() or token[0] in "+-.":
            return float(token)
        if token[0].isalpha() or token[0] == "_":
            return token
        raise ValueError("config text: expected a value, got %r at character %d" % (token, at))

    def message(closing):
        fields = {}
        while peek() != closing:
            name, at = take()
            if not (name[0].isalpha() or name[0] == "_"):
                raise ValueError("config text: expected a field name, got %r at character %d"
                                 % (name, at))
            if peek() == ":":
                take()
            token, at = take()
            if token in ("{", "<"):
                values = [message("}" if token == "{" else ">")]
            elif token == "[":
                values = []
                while peek() != "]":
                    values.append(scalar(*take()))
                    if peek() == ",":
                        take()
                take()
            else:
                values = [scalar(token, at)]
            fields.setdefault(name, []).extend(values)
            if peek() in (";", ","):
                take()
        if closing is not None:
            take()
        return fields

    return message(None)


def box_grid(boxes, column):
    """One column of a box table on the (z, x) grid of its box centres: the sorted x and z
    centres and a len(z) × len(x) array, NaN where the table has no box (or no value)."""
    xs, zs = np.unique(boxes["x_over_d"]), np.unique(boxes["z_over_d"])
    grid = np.full((len(zs), len(xs)), np.nan)
    grid[np.searchsorted(zs, boxes["z_over_d"]), np.searchsorted(xs, boxes["x_over_d"])] = \
        boxes[column]
    return xs, zs, grid


def thesis_clock_level(results):
    """The |γ̇^d|/2Ω on the drum's own clock that is one deformation per half-turn of the
    thesis's drum: a scaled drum turns ω/ω_paper times faster at equal Froude number, so the
    level is ω_paper/ω. None at paper scale, where the two clocks are one."""
    ratio = results["drum_speed_deg_per_s"] / results["paper_speed_deg_per_s"]
    return 1.0 / ratio if abs(ratio - 1.0) > 1e-6 else None


def depth_where_deformation_falls_below(profiles, results, threshold=1.0):
    """The first depth below the free surface where the width-averaged local deformation
    |γ̇^d|/2Ω is under the threshold (the green line of Fig. C.5 at 1), or None where it never
    is. Above z_surf a box holds a few grazing beads, so the search starts there."""
    deformation = profiles["local_deformation"]
    below = np.where(np.isfinite(deformation) & (deformation < threshold) &
                     (profiles["z_over_d"] > results.get("z_surf_diameters", 0.0)))[0]
    return float(profiles["z_over_d"][below[0]]) if below.size else None
