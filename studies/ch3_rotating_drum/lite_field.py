#!/usr/bin/python3
"""One drum field from its config to its kept record, the way `lite_records/` is made (README
"Kept lite records"):

    bazel run //studies/ch3_rotating_drum:lite_field -- --stem=drum_w21_mu0.6_w05.73_lite \\
        --work_dir=/abs/runs [--records_dir=/abs/records] [--threads=2] [--jobs=2] \\
        [--checkpoint_interval_steps=60000] [--seed=2 | --fill_seed=2] [--set=path=value,...]

With --seed=N (N >= 2) the field is another realisation, named <stem>_seed<N> in every path
below (as `drum_w21_mu0.4_w33.69_lite_seed2`): the seed draws the bead sizes, the fill and the
glued wall beads. With --fill_seed=N it is another fill of the same drum, named
<stem>_fill<N>: the study's seed N redraws the free beads while every glued layer keeps the
stock seed's beads (ParticleSource.seed set to it), as the experiment repeats its fills in one
physical drum and as the stock fields at several wall frictions share one drum. Steps, each
skipped when its output is already there, so that the same command picks a field up again after
the machine or the session stopped (a lite field takes 1-7 h on two cores):
  1. run: `rotating_drum --config=configs/<stem>.pbtxt` into <work_dir>/<stem>/, checkpointed
     every --checkpoint_interval_steps steps and resumed from that checkpoint (`--restart`: the
     same bytes as an unbroken run, tests/checkpoint_restart_test) when one is there; the run
     counts as done once its exit status 0 is recorded in <work_dir>/<stem>/run.done;
  2. record: `drum_reanalyse --output_run=<records_dir>/<stem>.h5` and its four tables;
  3. blocks: the halves and quarters of the sampling window (`--sampling_block=k/n`, n = 2, 4)
     into <records_dir>/blocks/<stem>_b<k>of<n>.h5 (README "Window to window");
  4. the readings that need the frames, which a record does not keep, into <work_dir>/<stem>/:
     App. C.2's glass-side θ_d and surface velocity (`drum_calibration --reanalyse`, c2/ and
     c2.txt) and the walls' traction (`wall_traction.py`, wall_traction.txt);
  5. the field's figures beside the run (`plot_drum.py`: Figs. 3.3, 3.5(a), C.4, C.5 as PNG),
     listed in <work_dir>/<stem>/figures.txt.
The records and blocks get no .xdmf (they have no frames to view). Steps 2-5 run --jobs at a
time, one thread each. Each step's output goes to <work_dir>/<stem>/logs/<step>.log; a failed
step stops the script with its name and the log's tail, and leaves nothing it half wrote (every
tool writes its files atomically). The config with its --set is checked by the engine
(--validate_only) before any folder is made.
"""
import argparse
import concurrent.futures
import glob
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from drum_tables import read_text_format  # noqa: E402

BLOCK_COUNTS = (2, 4)
# Steps whose tool prints its result rather than writing a file that marks it done.
PRINTOUT_STEPS = ("c2", "wall_traction", "figures")
LOG_TAIL_LINES = 15


class StepFailed(Exception):
    pass


def fail(message):
    sys.exit("lite_field: " + message)


def absolute(path, flag):
    """A path as the user meant it: `bazel run` starts in the runfiles, so a relative one is
    taken from the directory the command was typed in."""
    if not path:
        fail("%s is required" % flag)
    if os.path.isabs(path):
        return path
    base = os.environ.get("BUILD_WORKING_DIRECTORY", os.getcwd())
    return os.path.normpath(os.path.join(base, path))


def parse_flags(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--stem", required=True, help="configs/<stem>.pbtxt")
    parser.add_argument("--work_dir", default="", help="the run's folder goes under it")
    parser.add_argument("--records_dir", default="",
                        help="default: this checkout's studies/ch3_rotating_drum/lite_records "
                             "under `bazel run`")
    parser.add_argument("--threads", type=int, default=2, help="the run's threads, 1-64")
    parser.add_argument("--jobs", type=int, default=2,
                        help="re-reads at a time for steps 2-5, 1-16")
    parser.add_argument("--checkpoint_interval_steps", type=int, default=60000,
                        help="steps between checkpoints, >= 1000")
    parser.add_argument("--seed", type=int, default=None,
                        help="another realisation of the field (>= 2; the seed draws the bead "
                             "sizes, the fill and the glued wall beads): named <stem>_seed<N>")
    parser.add_argument("--fill_seed", type=int, default=None,
                        help="another fill of the same drum (>= 2): the free beads redrawn, the "
                             "glued layers kept; named <stem>_fill<N>")
    parser.add_argument("--set", action="append", default=[],
                        help="the run's --set overrides (may be repeated: they join in order)")
    parser.add_argument("--rotating_drum", required=True)
    parser.add_argument("--drum_reanalyse", required=True)
    parser.add_argument("--drum_calibration", required=True)
    flags = parser.parse_args(argv)
    flags.set = ",".join(given for given in flags.set if given)
    for name, value, low, high in (("--threads", flags.threads, 1, 64),
                                   ("--jobs", flags.jobs, 1, 16),
                                   ("--checkpoint_interval_steps",
                                    flags.checkpoint_interval_steps, 1000, None)):
        if value < low or (high is not None and value > high):
            fail("%s = %d: allowed %d%s" % (name, value, low,
                                            "-%d" % high if high is not None else " or more"))
    for flag, value in (("--seed", flags.seed), ("--fill_seed", flags.fill_seed)):
        if value is not None and value < 2:
            fail("%s = %d: allowed 2 or more (seed 1 is the stock configs': leave %s out)"
                 % (flag, value, flag))
    if flags.seed is not None and flags.fill_seed is not None:
        fail("--seed = %d and --fill_seed = %d: give one (a new drum, or a new fill of this one)"
             % (flags.seed, flags.fill_seed))
    seed_flags = "--seed or --fill_seed"
    for field, flag in (("output.checkpoint_interval_steps", "--checkpoint_interval_steps"),
                        ("seed", seed_flags), ("output.path", seed_flags)):
        if any(item.split("=")[0] == field for item in flags.set.split(",")):
            fail("--set = '%s': give %s through %s" % (flags.set, field, flag))
    flags.name = flags.stem
    if flags.seed is not None:
        flags.name = "%s_seed%d" % (flags.stem, flags.seed)
    if flags.fill_seed is not None:
        flags.name = "%s_fill%d" % (flags.stem, flags.fill_seed)
    flags.config = os.path.join(HERE, "configs", flags.stem + ".pbtxt")
    if os.sep in flags.stem or not os.path.isfile(flags.config):
        known = sorted(name[:-len(".pbtxt")] for name in os.listdir(os.path.join(HERE, "configs"))
                       if name.startswith("drum_") and name.endswith(".pbtxt"))
        fail("--stem = '%s': no configs/%s.pbtxt; allowed: %s"
             % (flags.stem, flags.stem, ", ".join(known)))
    flags.work_dir = absolute(flags.work_dir, "--work_dir")
    if not flags.records_dir and "BUILD_WORKSPACE_DIRECTORY" in os.environ:
        flags.records_dir = os.path.join(os.environ["BUILD_WORKSPACE_DIRECTORY"], "studies",
                                         "ch3_rotating_drum", "lite_records")
    flags.records_dir = absolute(flags.records_dir, "--records_dir")
    return flags


def read_config(config_path):
    with open(config_path) as f:
        return read_text_format(f.read())


def run_file_name(config_path):
    output = read_config(config_path).get("output", [{}])[0]
    path = output.get("path", [""])[0]
    if not path.endswith(".h5"):
        fail("%s: output.path = '%s' must name a .h5 file" % (config_path, path))
    return path


def run_step(name, command, log_dir, env=None):
    """Runs one step with its output in logs/<name>.log; raises StepFailed with the log's tail."""
    log_path = os.path.join(log_dir, name + ".log")
    with open(log_path, "w") as log:
        log.write(" ".join(command) + "\n")
        log.flush()
        status = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, env=env).returncode
    if status != 0:
        with open(log_path) as log:
            tail = "".join(log.readlines()[-LOG_TAIL_LINES:])
        raise StepFailed("step %s failed (exit %d); the end of %s:\n%s"
                         % (name, status, log_path, tail))
    return log_path


def remove_if_there(path):
    if os.path.exists(path):
        os.remove(path)


def glued_layers_kept(config_path):
    """--set items that give each glued layer without a seed of its own the stock study seed,
    so that its beads stay where the stock config puts them (granular/sim/build_system: a source
    with seed s draws from Rng(s) as a seedless one does from the study's seed s)."""
    config = read_config(config_path)
    study_seed = int(config.get("seed", [0])[0])
    return ["particles[%d].seed=%d" % (index, study_seed)
            for index, source in enumerate(config.get("particles", []))
            if "glued_layer" in source and not source.get("seed", [0])[0]]


def overrides(flags):
    items = [flags.set] if flags.set else []
    new_seed = flags.seed if flags.seed is not None else flags.fill_seed
    if new_seed is not None:
        items += ["seed=%d" % new_seed, "output.path=%s.h5" % flags.name]
    if flags.fill_seed is not None:
        items += glued_layers_kept(flags.config)
    items.append("output.checkpoint_interval_steps=%d" % flags.checkpoint_interval_steps)
    return ",".join(items)


def validate(flags):
    """The engine's own check of the config with its --set, before any folder is made."""
    checked = subprocess.run([flags.rotating_drum, "--config=" + flags.config,
                              "--set=" + overrides(flags), "--validate_only"],
                             capture_output=True, text=True)
    if checked.returncode != 0:
        fail("%s with --set=%s: %s" % (flags.config, overrides(flags),
                                       (checked.stderr or checked.stdout).strip()))


def simulate(flags, field_dir, run_path, log_dir):
    done_path = os.path.join(field_dir, "run.done")
    if os.path.exists(done_path) and os.path.exists(run_path):
        print("run: done before (%s)" % done_path)
        return
    checkpoint = os.path.join(field_dir, flags.name + ".ckpt")
    command = [flags.rotating_drum, "--config=" + flags.config, "--output_dir=" + field_dir,
               "--threads=%d" % flags.threads, "--checkpoint=" + checkpoint,
               "--set=" + overrides(flags)]
    resuming = os.path.exists(checkpoint)
    if resuming:
        command.append("--restart")
    print("run: %s %s (progress in %s)" % ("resuming" if resuming else "starting", flags.name,
                                           os.path.join(log_dir, "run.log")), flush=True)
    run_step("run", command, log_dir)
    with open(done_path, "w") as f:
        f.write("rotating_drum exited 0\n")


def reread_steps(flags, field_dir, run_path):
    """(name, output that marks it done, command, files to drop after) for steps 2-5."""
    steps = []
    record = os.path.join(flags.records_dir, flags.name + ".h5")
    steps.append(("record", record,
                  [flags.drum_reanalyse, "--run=" + run_path, "--output_run=" + record],
                  [record[:-3] + ".xdmf"]))
    for count in BLOCK_COUNTS:
        for index in range(1, count + 1):
            block = os.path.join(flags.records_dir, "blocks",
                                 "%s_b%dof%d.h5" % (flags.name, index, count))
            steps.append(("block_%dof%d" % (index, count), block,
                          [flags.drum_reanalyse, "--run=" + run_path,
                           "--sampling_block=%d/%d" % (index, count), "--output_run=" + block],
                          [block[:-3] + ".xdmf"]))
    c2_dir = os.path.join(field_dir, "c2")
    steps.append(("c2", os.path.join(field_dir, "c2.txt"),
                  [flags.drum_calibration, "--reanalyse=" + run_path, "--output_dir=" + c2_dir],
                  []))
    steps.append(("wall_traction", os.path.join(field_dir, "wall_traction.txt"),
                  ["/usr/bin/python3", os.path.join(HERE, "wall_traction.py"), run_path], []))
    # plot_drum.py draws beside the run file, not into the records' folder.
    steps.append(("figures", os.path.join(field_dir, "figures.txt"),
                  ["/usr/bin/python3", os.path.join(HERE, "plot_drum.py"), run_path], []))
    return steps


def reread(flags, field_dir, run_path, log_dir):
    os.makedirs(os.path.join(flags.records_dir, "blocks"), exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    pending = []
    for name, output, command, drop in reread_steps(flags, field_dir, run_path):
        if os.path.exists(output):
            print("%s: done before (%s)" % (name, output))
            for path in drop:  # a step stopped between its output and this
                remove_if_there(path)
        else:
            pending.append((name, output, command, drop))

    def one(step):
        name, output, command, drop = step
        log_path = run_step(name, command, log_dir, env)
        for path in drop:
            remove_if_there(path)
        if name in PRINTOUT_STEPS:
            # The printout (for the figures, the PNGs drawn) marks the step done; written last,
            # under a temporary name, so that a stopped step is redone rather than taken as done.
            with open(log_path) as log:
                body = "".join(log.readlines()[1:])
            if name == "figures":
                body += "".join(path + "\n" for path in sorted(glob.glob(run_path[:-3] + ".*.png")))
            with open(output + ".tmp", "w") as f:
                f.write(body)
            os.replace(output + ".tmp", output)
        return "%s: wrote %s" % (name, output)

    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=flags.jobs) as pool:
        for future in [pool.submit(one, step) for step in pending]:
            try:
                print(future.result(), flush=True)
            except StepFailed as error:
                failures.append(str(error))
    if failures:
        fail("\n".join(failures))


def main(argv):
    flags = parse_flags(argv)
    validate(flags)
    field_dir = os.path.join(flags.work_dir, flags.name)
    log_dir = os.path.join(field_dir, "logs")
    os.makedirs(log_dir, exist_ok=True)
    run_path = os.path.join(field_dir, run_file_name(flags.config) if flags.name == flags.stem
                            else flags.name + ".h5")
    try:
        simulate(flags, field_dir, run_path, log_dir)
    except StepFailed as error:
        fail(str(error))
    reread(flags, field_dir, run_path, log_dir)
    print("%s: record and blocks in %s; the frames' readings in %s/{c2.txt,wall_traction.txt}. "
          "Window errors: block_spread.py %s" % (flags.name, flags.records_dir, field_dir,
                                                 os.path.join(flags.records_dir,
                                                              flags.name + ".h5")))


if __name__ == "__main__":
    main(sys.argv[1:])
