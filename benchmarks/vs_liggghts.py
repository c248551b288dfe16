#!/usr/bin/python3
"""Side-by-side benchmark against LIGGGHTS 3.8 on the shared settle workloads.

Runs, in one invocation and interleaved so machine load hits both alike:
  lattice: 20,000 beads falling from the lattice (settle.data), NSTEPS steps (anchor: 20,000)
  dense:   the settled bed (settled_40k.data), 2,000 steps
each on one core and on two (OpenMP threads for us, MPI ranks for LIGGGHTS). Checks that the two
engines agree on the physics at the end (centre-of-mass height, pair-contact count) and prints
particle-steps/s, their ratio, and peak memory per particle. Last line:
  vs_liggghts ratio_1core=<x> ratio_2core=<y> bytes_per_particle_ratio=<z>
(dense bed; ours over theirs for speed, theirs over ours for memory: bigger is better).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

# Agreement tolerances. The dense bed barely moves in 2,000 steps, so the engines must agree
# closely; the falling lattice is chaotic after impact (LIGGGHTS and LAMMPS differ by 0.8% in
# centre-of-mass height at 20k steps, shared/anchors/README.md), so it gets a looser bound.
COM_TOLERANCE = {"dense": 0.002, "lattice": 0.02}
CONTACT_TOLERANCE = {"dense": 0.03, "lattice": 0.10}


def run_ours(binary, config, data, steps, threads):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="true")
    out = subprocess.run([binary, f"--config={config}", f"--data_file={data}", f"--steps={steps}",
                          f"--threads={threads}"], capture_output=True, text=True, env=env,
                         check=True).stdout
    fields = dict(item.split("=") for item in out.split())
    return {"rate": float(fields["particle_steps_per_s"]), "com_z": float(fields["com_z_m"]),
            "contacts": int(fields["contacts"]),
            "bytes": int(fields["peak_rss_bytes"]), "particles": int(fields["particles"])}


def run_liggghts(anchor_dir, data, steps, ranks):
    work = tempfile.mkdtemp(prefix="vs_liggghts_")
    shutil.copy(os.path.join(anchor_dir, "in.settle"), work)
    command = ["/usr/bin/time", "-f", "MAXRSS_KB %M", "mpirun", "--allow-run-as-root", "-np",
               str(ranks), "--bind-to", "core", "liggghts", "-in", "in.settle", "-var", "DATA",
               data, "-var", "NSTEPS", str(steps), "-var", "THERMO", str(steps), "-echo", "none"]
    done = subprocess.run(command, cwd=work, capture_output=True, text=True, check=True)
    text = done.stdout + done.stderr
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                     text)
    if loop is None:
        sys.exit("vs_liggghts: LIGGGHTS printed no loop time:\n" + text[-2000:])
    seconds, atoms = float(loop.group(1)), int(loop.group(4))
    # thermo: step atoms ke rke zavg zmax cnsum cpu; the last row is the final step.
    rows = [line.split() for line in text.splitlines()
            if re.match(r"^\s*\d+\s+\d+\s+[0-9.eE+-]+", line)]
    final = [row for row in rows if int(row[0]) == steps][-1]
    # /usr/bin/time reports mpirun's largest child: one rank. Memory per particle counts all.
    max_rss_kb = int(re.search(r"MAXRSS_KB (\d+)", text).group(1))
    shutil.rmtree(work, ignore_errors=True)
    return {"rate": steps * atoms / seconds, "com_z": float(final[4]),
            "contacts": int(float(final[6])) // 2, "bytes": max_rss_kb * 1024 * ranks,
            "particles": atoms}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ours", required=True, help="settle_workload binary")
    parser.add_argument("--config", required=True, help="settle_anchor.pbtxt")
    parser.add_argument("--anchors", default="", help="shared/anchors/settle directory")
    parser.add_argument("--lattice_steps", type=int, default=20000)
    parser.add_argument("--dense_steps", type=int, default=2000)
    parser.add_argument("--workloads", default="dense,lattice")
    args = parser.parse_args()
    anchors = args.anchors
    if not anchors:
        root = os.environ.get("BUILD_WORKSPACE_DIRECTORY", os.getcwd())
        anchors = os.path.join(root, "..", "shared", "anchors", "settle")
    anchors = os.path.abspath(anchors)
    if shutil.which("liggghts") is None:
        sys.exit("vs_liggghts: LIGGGHTS is not installed; run `bash tools/setup.sh --with-peers`")
    files = {"dense": "settled_40k.data", "lattice": "settle.data"}
    steps = {"dense": args.dense_steps, "lattice": args.lattice_steps}
    ratios = {}
    agree = True
    print(f"{'workload':8} {'cores':>5} {'ours p-steps/s':>15} {'LIGGGHTS':>12} {'ratio':>6} "
          f"{'ours B/particle':>15} {'LIGGGHTS':>9} {'com_z ours/theirs [mm]':>24} "
          f"{'contacts ours/theirs':>21}")
    for workload in args.workloads.split(","):
        data = os.path.join(anchors, files[workload])
        for cores in (1, 2):
            theirs = run_liggghts(anchors, data, steps[workload], cores)
            ours = run_ours(args.ours, os.path.abspath(args.config), data, steps[workload], cores)
            ratio = ours["rate"] / theirs["rate"]
            com_error = abs(ours["com_z"] - theirs["com_z"]) / theirs["com_z"]
            contact_error = abs(ours["contacts"] - theirs["contacts"]) / theirs["contacts"]
            ok = com_error <= COM_TOLERANCE[workload] and contact_error <= CONTACT_TOLERANCE[workload]
            agree = agree and ok
            print(f"{workload:8} {cores:5d} {ours['rate']:15.3e} {theirs['rate']:12.3e} "
                  f"{ratio:6.2f} {ours['bytes'] / ours['particles']:15.0f} "
                  f"{theirs['bytes'] / theirs['particles']:9.0f} "
                  f"{ours['com_z'] * 1e3:11.4f}/{theirs['com_z'] * 1e3:.4f} "
                  f"{ours['contacts']:10d}/{theirs['contacts']:<10d}{'' if ok else '  DISAGREE'}")
            if workload == "dense":
                ratios[cores] = ratio
                if cores == 1:
                    memory_ratio = (theirs["bytes"] / theirs["particles"]) / (
                        ours["bytes"] / ours["particles"])
    if not agree:
        print("vs_liggghts: the engines disagree on the physics beyond tolerance (see DISAGREE)")
    if "dense" in args.workloads:
        print(f"vs_liggghts ratio_1core={ratios[1]:.2f} ratio_2core={ratios[2]:.2f} "
              f"bytes_per_particle_ratio={memory_ratio:.2f}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
