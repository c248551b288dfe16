#!/usr/bin/python3
"""Side-by-side LS-DEM benchmark against YADE 2023.02a's level-set DEM (project issue 6).

Runs, in one invocation and interleaved so machine load hits both alike, the YADE anchor
(../shared/anchors/lsdem/ls_settle.py: 100 superellipsoids, 102 surface nodes, grid 31x25x21,
settling in a box of 5 walls for NSTEPS steps) in YADE and in this engine (lsdem_workload on
configs/yade_lsdem.pbtxt, started from the very poses YADE draws), on 1 and on 2 threads. Prints
body-steps/s, their ratio, peak memory per body, grid and node counts, and a physics cross-check
of the end state (mean body height, contact count). Then benchmarks this engine alone on 1,000
octahedral frames (3D) and 400 chapter-2 grains (2D). Appends the figures to
benchmarks/history.jsonl. Last line:
  vs_yade_lsdem ratio_1core=<x> ratio_2core=<y> bytes_per_body_ratio=<z>
(ours over theirs for speed, theirs over ours for memory: bigger is better).
"""
import argparse
import datetime
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

# Physics cross-check of the end state (1-thread runs, same start poses). The engines differ in
# damping (YADE: Cundall local damping 0.3, which also slows the free fall to 0.7 g; here: a
# restitution dashpot e = 0.734 and an undamped fall), so the trajectories part at the first
# impact and only the settled bed compares:
#   mean body height: within 15 %. Over start orientations this engine's bed varies by +-4 %
#     (1.160 and 1.259 mm for two orientation sets); YADE's bed is still compacting after 40,000
#     steps (its mean height fell 1.2 % over the last quarter, unbalanced-force ratio ~0.9) and
#     its local damping, which brakes every moving body, leaves a looser bed.
#   contacts (pairs + walls): ours / YADE in [0.8, 2.0]. YADE tests only the first body's nodes
#     against the second's level set, so it misses pairs that touch only through the second
#     body's nodes, which both-way detection here counts: its count is a lower bound of ours on
#     the same bed (0.8 leaves room for the looser bed), and 2 allows each touching pair to be
#     seen from one side only.
HEIGHT_TOLERANCE = 0.15
CONTACT_RATIO_RANGE = (0.8, 2.0)

YADE_CHUNK = re.compile(r"^chunk (\d+) wall ([0-9.]+) zavg ([0-9.eE+-]+) contacts (\d+)", re.M)


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def yade_start_poses(nb, path):
    """The lattice and random orientations of ls_settle.py, drawn with the same generator."""
    nx = max(2, int(math.ceil(math.sqrt(nb / 4.0))))
    pitch = 1.9e-3
    layers = int(math.ceil(nb / float(nx * nx)))
    rng = random.Random(1)
    k = 0
    with open(path, "w") as out:
        for layer in range(layers):
            for i in range(nx):
                for j in range(nx):
                    if k >= nb:
                        break
                    axis = [rng.random() - 0.5, rng.random() - 0.5, rng.random() - 0.5]
                    norm = math.sqrt(sum(a * a for a in axis))
                    angle = rng.random() * 2 * math.pi
                    s = math.sin(angle / 2) / norm
                    out.write("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n" % (
                        (i + 0.5) * pitch, (j + 0.5) * pitch, 1.2e-3 + layer * pitch,
                        math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s))
                    k += 1


# YADE 2023.02a computes a LevelSet shape's bounding-box corners lazily in Bo1_LevelSet_Aabb, on
# the shape that ls_settle.py shares between all bodies; with 2 threads the first step can race
# and append more than 8 corners, after which every bound update logs this error (hundreds of
# lines per step), which slows YADE several-fold. Such a run is not YADE's speed: it is retried.
YADE_CORNER_RACE = "shape.corners computed but not 8 of them"
YADE_TRIES = 3


def run_yade(script, nb, steps, threads):
    for attempt in range(1, YADE_TRIES + 1):
        work = tempfile.mkdtemp(prefix="vs_yade_lsdem_")
        env = dict(os.environ, NB=str(nb), NSTEPS=str(steps), OMP_NUM_THREADS=str(threads))
        log_path = os.path.join(work, "yade.log")
        with open(log_path, "w") as log:
            subprocess.run(["yade", "-j%d" % threads, "-n", "-x", script], cwd=work, env=env,
                           stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        raced = 0
        lines = []
        with open(log_path, errors="replace") as log:
            for line in log:
                if YADE_CORNER_RACE in line:
                    raced += 1
                else:
                    lines.append(line)
        shutil.rmtree(work, ignore_errors=True)
        text = "".join(lines)
        if raced == 0:
            break
        print("  (YADE -j%d run %d: %d corner-race errors, YADE's own bug; retrying)" % (
            threads, attempt, raced))
    result = re.search(r"^RESULT (\{.*\})$", text, re.M)
    if result is None:
        sys.exit("vs_yade_lsdem: YADE printed no RESULT line:\n" + text[-3000:])
    fields = json.loads(result.group(1))
    chunks = YADE_CHUNK.findall(text)
    last = chunks[-1]
    return {"rate": fields["body_steps_per_s"], "bodies": fields["NB"],
            "bytes": fields["peak_rss_MB"] * 1024 * 1024, "height": float(last[2]),
            "contacts": int(last[3]), "grid": "x".join(str(n) for n in fields["grid_nGP"]),
            "nodes": fields["nSurfNodes"], "threads": fields["threads"], "dt": fields["dt"],
            "steps": fields["steps"], "raced": raced}


def run_ours(binary, config, steps, threads, poses=None, warmup=0):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="true")
    command = [binary, "--config=" + config, "--steps=%d" % steps, "--threads=%d" % threads,
               "--warmup_steps=%d" % warmup]
    if poses:
        command.append("--orientations=" + poses)
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        sys.exit("vs_yade_lsdem: lsdem_workload failed:\n" + done.stderr[-3000:])
    fields = dict(item.split("=", 1) for item in done.stdout.split())
    return {"rate": float(fields["body_steps_per_s"]), "bodies": int(fields["bodies"]),
            "bytes": int(fields["peak_rss_bytes"]), "height": float(fields["mean_height_m"]),
            "contacts": int(fields["contacts"]), "grid": fields["grid"],
            "nodes": int(fields["surface_nodes"]), "grid_nodes": int(fields["grid_nodes"]),
            "shapes": int(fields["shapes"]), "dt": float(fields["dt_s"]), "fields": fields}


def append_history(path, record):
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                check=True, cwd=os.path.dirname(path) or ".").stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    record = dict(record, commit=commit,
                  date=datetime.datetime.now(datetime.timezone.utc).isoformat())
    with open(path, "a") as history:
        history.write(json.dumps(record, sort_keys=True) + "\n")
    print("appended %d results to %s" % (len(record["benchmarks"]), path))


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ours", required=True, help="lsdem_workload binary")
    parser.add_argument("--config", required=True, help="yade_lsdem.pbtxt")
    parser.add_argument("--frames_config", default="", help="lsdem_frames.pbtxt")
    parser.add_argument("--grains_config", default="", help="lsdem_grains_2d.pbtxt")
    parser.add_argument("--anchor", default="", help="shared/anchors/lsdem/ls_settle.py")
    parser.add_argument("--steps", type=int, default=40000, help="YADE anchor: NSTEPS")
    parser.add_argument("--frame_warmup_steps", type=int, default=3000)
    parser.add_argument("--frame_steps", type=int, default=300)
    parser.add_argument("--grain_warmup_steps", type=int, default=20000)
    parser.add_argument("--grain_steps", type=int, default=3000)
    parser.add_argument("--skip_ours_only", action="store_true",
                        help="only the YADE comparison (no frames, no 2D grains)")
    parser.add_argument("--history", default=None,
                        help="history file to append to ('' = none; default "
                             "benchmarks/history.jsonl in the workspace)")
    args = parser.parse_args()
    root = os.environ.get("BUILD_WORKSPACE_DIRECTORY", os.getcwd())
    anchor = args.anchor or os.path.join(root, "..", "shared", "anchors", "lsdem", "ls_settle.py")
    anchor = os.path.abspath(anchor)
    history = (os.path.join(root, "benchmarks", "history.jsonl") if args.history is None
               else args.history)
    if shutil.which("yade") is None:
        sys.exit("vs_yade_lsdem: YADE is not installed; run `bash tools/setup.sh --with-peers`")
    version = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "yade"], capture_output=True,
                             text=True).stdout.strip()
    load_start = uptime()
    print("machine load at start: " + load_start)
    print("YADE %s (%s); anchor %s, %d steps" % (version, shutil.which("yade"), anchor,
                                                  args.steps))
    work = tempfile.mkdtemp(prefix="vs_yade_lsdem_poses_")
    poses = os.path.join(work, "yade_poses.txt")
    nb = 100
    yade_start_poses(nb, poses)
    config = os.path.abspath(args.config)

    print("%-16s %5s %14s %10s %6s %11s %8s %9s %5s %22s %20s" % (
        "workload", "cores", "ours b-steps/s", "YADE", "ratio", "ours B/body", "YADE",
        "grid", "nodes", "height ours/YADE [mm]", "contacts ours/YADE"))
    ratios, results, agree = {}, [], True
    for cores in (1, 2):
        theirs = run_yade(anchor, nb, args.steps, cores)
        ours = run_ours(args.ours, config, args.steps, cores, poses)
        ratio = ours["rate"] / theirs["rate"]
        ratios[cores] = ratio
        ours_per_body = ours["bytes"] / ours["bodies"]
        theirs_per_body = theirs["bytes"] / theirs["bodies"]
        note = ""
        if cores == 1:
            memory_ratio = theirs_per_body / ours_per_body
            height_error = abs(ours["height"] - theirs["height"]) / theirs["height"]
            contact_ratio = ours["contacts"] / max(1, theirs["contacts"])
            agree = (height_error <= HEIGHT_TOLERANCE and
                     CONTACT_RATIO_RANGE[0] <= contact_ratio <= CONTACT_RATIO_RANGE[1])
            note = "" if agree else "  DISAGREE"
        if theirs["raced"]:
            note += "  (YADE corner race in every try: its rate is not valid)"
        if ours["grid"] != theirs["grid"] or ours["nodes"] != theirs["nodes"]:
            note += "  (grid/nodes differ)"
        print("%-16s %5d %14.3e %10.3e %6.2f %11.0f %8.0f %9s %2d/%-3d %10.4f/%-11.4f %8d/%-8d%s" % (
            "superellipsoids", cores, ours["rate"], theirs["rate"], ratio, ours_per_body,
            theirs_per_body, ours["grid"], ours["nodes"], theirs["nodes"], ours["height"] * 1e3,
            theirs["height"] * 1e3, ours["contacts"], theirs["contacts"], note))
        for engine, r in (("granular", ours), ("yade", theirs)):
            results.append({"name": "lsdem_superellipsoids/%s/threads:%d" % (engine, cores),
                            "body_steps_per_s": r["rate"], "bodies": r["bodies"],
                            "steps": args.steps, "peak_rss_bytes": r["bytes"],
                            "grid": r["grid"], "surface_nodes": r["nodes"],
                            "mean_height_m": r["height"], "contacts": r["contacts"]})
    shutil.rmtree(work, ignore_errors=True)

    if not args.skip_ours_only:
        print("ours only (no peer):")
        print("%-16s %5s %14s %8s %6s %12s %14s %9s %12s" % (
            "workload", "cores", "ours b-steps/s", "bodies", "steps", "grid", "grid nodes",
            "nodes", "contacts"))
        for name, cfg, warmup, steps in (
                ("octahedral_frames", args.frames_config, args.frame_warmup_steps,
                 args.frame_steps),
                ("ch2_grains_2d", args.grains_config, args.grain_warmup_steps, args.grain_steps)):
            if not cfg:
                continue
            for cores in (1, 2):
                r = run_ours(args.ours, os.path.abspath(cfg), steps, cores, warmup=warmup)
                print("%-16s %5d %14.3e %8d %6d %12s %14d %9d %12d" % (
                    name, cores, r["rate"], r["bodies"], steps, r["grid"] +
                    ("" if r["shapes"] == 1 else " (+%d)" % (r["shapes"] - 1)),
                    r["grid_nodes"], r["nodes"], r["contacts"]))
                results.append({"name": "lsdem_%s/granular/threads:%d" % (name, cores),
                                "body_steps_per_s": r["rate"], "bodies": r["bodies"],
                                "steps": steps, "warmup_steps": warmup,
                                "peak_rss_bytes": r["bytes"], "grid": r["grid"],
                                "grid_nodes_all_shapes": r["grid_nodes"],
                                "surface_nodes": r["nodes"], "contacts": r["contacts"]})
    load_end = uptime()
    print("machine load at end: " + load_end)
    if not agree:
        print("vs_yade_lsdem: the engines disagree on the settled bed beyond tolerance "
              "(height %.0f %%, contact ratio %.1f-%.1f; see DISAGREE)" % (
                  100 * HEIGHT_TOLERANCE, CONTACT_RATIO_RANGE[0], CONTACT_RATIO_RANGE[1]))
    if history:
        append_history(history, {"suite": "vs_yade_lsdem", "benchmarks": results,
                                 "context": {"load_start": load_start, "load_end": load_end,
                                             "yade_version": version}})
    print("vs_yade_lsdem ratio_1core=%.2f ratio_2core=%.2f bytes_per_body_ratio=%.2f" % (
        ratios[1], ratios[2], memory_ratio))
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
