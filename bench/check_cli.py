#!/usr/bin/env python3
"""What `cfplan check -j 1` costs per segment, files included: 200 random 10-piece CSV
trajectories (check_jobs.py's generator, seed 7) checked in one process with refined peaks
and with --fast, the minimum wall time of several runs. A benchmark, not a test.
    bench/check_cli.py build/cfplan [FILES=200] [RUNS=5] [--keep=DIR] [--files=DIR]
--files=DIR checks the CSV files already in DIR instead, e.g. bench_feasibility's own
(`build/bench/bench_feasibility --write-files=DIR`): the library's figure and the CLI's on
the same flights.
"""
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_jobs import write_flights  # noqa: E402
import random  # noqa: E402


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    keep = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--keep=")), None)
    given = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--files=")), None)
    binary = args[0] if args else "build/cfplan"
    count = int(args[1]) if len(args) > 1 else 200
    runs = int(args[2]) if len(args) > 2 else 5
    rng = random.Random(7)
    with tempfile.TemporaryDirectory() as scratch:
        folder = keep or scratch
        os.makedirs(folder, exist_ok=True)
        if given:
            files = sorted(os.path.join(given, f) for f in os.listdir(given) if f.endswith(".csv"))[:count]
            count = len(files)
        else:
            files = write_flights(folder, count, rng)
        segments = 10 * count
        print(f"{count} files of 10 pieces{' from ' + given if given else ''}, cfplan check -j 1 --quiet, minimum of {runs} runs")
        for mode in ([], ["--fast"]):
            best = float("inf")
            for _ in range(runs):
                t0 = time.perf_counter()
                subprocess.run([binary, "check", "--quiet", "-j", "1"] + mode + files, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                best = min(best, time.perf_counter() - t0)
            print(f"  {'--fast' if mode else 'refined':8s}: {1e6 * best / segments:7.1f} us per segment ({1e3 * best:.0f} ms in all)")


if __name__ == "__main__":
    main()
