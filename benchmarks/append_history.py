#!/usr/bin/python3
"""Appends a Google Benchmark JSON result to benchmarks/history.jsonl (one line per run), with
the commit and date, as input for the dashboard.

Usage: bazel run //benchmarks:contact_kernel_benchmark -- --benchmark_format=json > r.json
       /usr/bin/python3 benchmarks/append_history.py r.json
"""
import datetime
import json
import subprocess
import sys


def main(argv):
    if len(argv) != 2:
        sys.exit("usage: append_history.py <google-benchmark.json>")
    with open(argv[1]) as handle:
        result = json.load(handle)
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    record = {
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(),
        "commit": commit,
        "context": result.get("context", {}),
        "benchmarks": result.get("benchmarks", []),
    }
    with open("benchmarks/history.jsonl", "a") as history:
        history.write(json.dumps(record, sort_keys=True) + "\n")
    print(f"appended {len(record['benchmarks'])} results to benchmarks/history.jsonl")


if __name__ == "__main__":
    main(sys.argv)
