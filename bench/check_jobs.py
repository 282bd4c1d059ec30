#!/usr/bin/env python3
"""How `cfplan check -j K` scales: a fleet of random 10-piece CSV trajectories (smooth,
C3 at the joins: each piece a degree-7 Hermite interpolant of random knot states) checked
with 1, 2, ... jobs, refined peaks and --fast. Prints wall time per file and the speed-up.
A benchmark, not a test.
    bench/check_jobs.py build/cfplan [FILES=200] [JOBS=1,2,4]
"""
import math
import os
import random
import subprocess
import sys
import tempfile
import time


def hermite7(p0, p1, t):
    """Coefficients (ascending, local time) of the degree-7 piece with end derivatives
    0..3 given in p0 and p1 over duration t."""
    rows, rhs = [], []
    for end, state in ((0.0, p0), (t, p1)):
        for d in range(4):
            row = [0.0] * 8
            for k in range(d, 8):
                row[k] = math.factorial(k) / math.factorial(k - d) * end ** (k - d)
            rows.append(row)
            rhs.append(state[d])
    return solve(rows, rhs)


def solve(a, b):
    """Gaussian elimination with partial pivoting (8 x 8: no numpy needed)."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n + 1):
                m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in reversed(range(n)):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


def random_flight(rng, pieces=10):
    knots = []
    for k in range(pieces + 1):
        rest = k in (0, pieces)
        axis = lambda lo, hi, v: [rng.uniform(lo, hi)] + ([0.0] * 3 if rest else [rng.uniform(-v, v), rng.uniform(-1, 1), 0.0])
        knots.append([axis(-2, 2, 0.4), axis(-2, 2, 0.4), axis(0.5, 2, 0.2), axis(-1, 1, 0.2)])
    lines = ["duration," + ",".join(f"{a}^{i}" for a in ("x", "y", "z", "yaw") for i in range(8))]
    for k in range(pieces):
        t = rng.uniform(2.5, 4.0)
        coefficients = []
        for a in range(4):
            coefficients += hermite7(knots[k][a], knots[k + 1][a], t)
        lines.append(",".join(repr(v) for v in [t] + coefficients))
    return "\n".join(lines) + "\n"


def write_flights(folder, count, rng):
    """`count` random 10-piece CSV files in `folder` (f0000.csv, ...); their paths."""
    files = []
    for i in range(count):
        path = os.path.join(folder, f"f{i:04d}.csv")
        with open(path, "w") as f:
            f.write(random_flight(rng))
        files.append(path)
    return files


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/cfplan"
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    jobs = [int(j) for j in (sys.argv[3] if len(sys.argv) > 3 else f"1,2,{os.cpu_count()}").split(",")]
    rng = random.Random(7)
    with tempfile.TemporaryDirectory() as folder:
        files = write_flights(folder, count, rng)
        print(f"{count} files of 10 pieces, {os.cpu_count()} cores")
        for mode in ([], ["--fast"]):
            base = None
            for j in jobs:
                t0 = time.perf_counter()
                subprocess.run([binary, "check", "--quiet", "-j", str(j)] + mode + files, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                wall = time.perf_counter() - t0
                base = base or wall
                print(f"  {'--fast' if mode else 'refined':8s} -j {j:2d}: {1e3 * wall / count:7.2f} ms per file, speed-up {base / wall:4.2f}")


if __name__ == "__main__":
    main()
