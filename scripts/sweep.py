#!/usr/bin/env python3
"""Random-mission sweep: generates seeded missions of the kinds that broke earlier
versions (floor take-offs and landings, points near the walls, close pairs, yaw, holds,
priorities, boxes, spheres and cylinders, long flights needing blob sequences), solves each
with build/cfplan and checks every firmware output independently with `cfplan check`.

    scripts/sweep.py [--count N] [--seed S] [--binary build/cfplan] [--keep DIR]

Prints one line per mission and a tally of exit codes; exits 1 when any solve ends in
something other than 0 (solved), 2 (invalid, e.g. a point inside an obstacle) or 3
(planning failed), or when a solved mission's output fails the check. Standard library only.
"""
import argparse
import json
import os
import random
import subprocess
import sys
import tempfile


def mission(rng, k):
    w = rng.choice([1.5, 2.5, 4.0, 6.0])
    h = rng.choice([1.5, 2.5, 3.0])
    room = 0.121  # cf21 radius 0.07 m + clearance 0.05 m, and a millimetre
    lines = [
        "cfplan: 1",
        f"name: sweep{k}",
        "limits: {velocity: %g, acceleration: %g, tilt: %g, yaw_rate: %g}"
        % (rng.choice([0.3, 1.0, 2.0, 3.0]), rng.choice([0.5, 2.0, 5.0]), rng.choice([0.4, 0.7, 1.1]), rng.choice([0.5, 3.0])),
        f"workspace: {{min: [{-w}, {-w}, 0], max: [{w}, {w}, {h}]}}",
    ]
    start_z = rng.choice([0.0, 0.0, 0.3, 1.0])
    lines.append(f"start: {{position: [0, 0, {start_z}], yaw: {rng.uniform(-3, 3):.3f}}}")
    finish = rng.choice(["start", "last", "fixed"])
    if finish == "fixed":
        lines.append(f"finish: {{position: [{rng.uniform(-w + 0.3, w - 0.3):.3f}, {rng.uniform(-w + 0.3, w - 0.3):.3f}, 0.0]}}")
    else:
        lines.append(f"finish: {finish}")
    lines.append("waypoints:")
    n = rng.choice([3, 6, 12, 25, 45])
    p = [0.0, 0.0, 1.0]
    for i in range(n):
        if i and rng.random() < 0.3:
            p = [p[0] + rng.uniform(-0.15, 0.15), p[1] + rng.uniform(-0.15, 0.15), p[2] + rng.uniform(-0.1, 0.1)]
        else:
            p = [rng.uniform(-w, w), rng.uniform(-w, w), rng.uniform(0, h)]
        p = [min(max(p[0], -w + room), w - room), min(max(p[1], -w + room), w - room), min(max(p[2], room), h - room)]
        extra = ""
        if rng.random() < 0.3:
            extra += f", yaw: {rng.uniform(-3.1, 3.1):.3f}"
        if rng.random() < 0.15:
            extra += ", hold: 0.5"
        lines.append(f"  - {{id: w{i}, position: [{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}], priority: {1 + i % 3}{extra}}}")
    if rng.random() < 0.5:
        lines.append("obstacles:")
        for j in range(rng.choice([1, 2, 4])):
            c = [rng.uniform(-w, w), rng.uniform(-w, w), rng.uniform(0.3, h)]
            kind = rng.choice(["box", "sphere", "cylinder"])
            if kind == "box":
                lines.append(f"  - box: {{center: [{c[0]:.2f}, {c[1]:.2f}, {c[2]:.2f}], size: [0.4, 0.6, 0.5]}}")
            elif kind == "sphere":
                lines.append(f"  - sphere: {{center: [{c[0]:.2f}, {c[1]:.2f}, {c[2]:.2f}], radius: 0.25}}")
            else:
                lines.append(f"  - cylinder: {{center: [{c[0]:.2f}, {c[1]:.2f}, {c[2]:.2f}], radius: 0.15, height: 1.0}}")
    lines.append("output: {formats: [poly4d, compressed, json]}")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--binary", default="build/cfplan")
    ap.add_argument("--keep", help="keep the missions and outputs in this folder")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    root = a.keep or tempfile.mkdtemp(prefix="cfplan-sweep-")
    os.makedirs(root, exist_ok=True)
    tally, bad = {}, 0
    for k in range(a.count):
        path = os.path.join(root, f"sweep{k}.yaml")
        with open(path, "w") as f:
            f.write(mission(rng, k))
        out = os.path.join(root, f"out{k}")
        r = subprocess.run([a.binary, "solve", "--json", path, "-o", out], capture_output=True, text=True, timeout=900)
        tally[r.returncode] = tally.get(r.returncode, 0) + 1
        line = f"sweep{k}: exit {r.returncode}"
        if r.returncode == 0:
            doc = json.loads(r.stdout)
            line += f", {doc['duration_s']:.1f} s, {doc['pieces']} pieces, {doc['handover_stops']} hand-over stops"
            manifests = [o["path"] for o in doc["outputs"] if o["format"] == "manifest"]
            split = {os.path.basename(m).split(".")[-3] for m in manifests}  # NAME.<format>.manifest.json
            targets = manifests + [o["path"] for o in doc["outputs"] if o["format"] in ("poly4d", "compressed") and o["format"] not in split]
            for t in targets:
                c = subprocess.run([a.binary, "check", "--quiet", "--mission", path, t], capture_output=True, text=True)
                if c.returncode != 0:
                    bad += 1
                    line += f"; CHECK FAILED {t}: {c.stderr.strip()[:200]}"
        elif r.returncode not in (2, 3):
            bad += 1
            line += " UNEXPECTED: " + r.stderr.strip()[:300]
        else:
            line += ": " + r.stderr.strip().splitlines()[-1][:200] if r.stderr.strip() else ""
        print(line, flush=True)
    print("exit codes:", dict(sorted(tally.items())), "failures:", bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
