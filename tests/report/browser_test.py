#!/usr/bin/env python3
"""The HTML reports in a real browser: Debian's Chromium, headless and offline (name
resolution and the proxy point nowhere). For a solved mission, a Crazyswarm figure-8 CSV
drawn by `cfplan plot`, a batch `cfplan check --report` and a fleet, it checks that the page runs
without errors, fetches nothing, renders a screenshot that is not blank, and that its data
island holds exactly the trajectories it was given. Also that `plot -o FILE.svg` is
well-formed SVG. Exits 77 (skipped) when Chromium is not installed.

    browser_test.py CFPLAN_BINARY SOURCE_DIR
"""
import html as html_text
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

SKIP = 77


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300, **kw)
    return r


def browse(browser, html, *extra):
    args = [browser, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            "--window-size=1280,1400", "--virtual-time-budget=4000", "--host-resolver-rules=MAP * ~NOTFOUND",
            "--proxy-server=http://127.0.0.1:9", "--no-first-run", "--disable-extensions", "--user-data-dir=" + tempfile.mkdtemp()]
    return run(args + list(extra) + ["file://" + os.path.abspath(html)])


def png_pixels(path):
    """Decodes an 8-bit RGB/RGBA PNG (what Chromium writes): rows of pixels."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", chunk[:10])
            assert depth == 8 and colour in (2, 6), "unexpected PNG type"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = prev[x], prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return rows, channels


class Failure(Exception):
    pass


def expect(cond, what):
    if not cond:
        raise Failure(what)


def check_page(browser, html, expected_pieces):
    text = open(html, encoding="utf-8").read()
    # Nothing is loaded from outside the file.
    expect(not re.search(r"<(script|img|link|iframe)[^>]+(src|href)\s*=", text, re.I), html + ": references an outside resource")
    island = re.search(r'<script type="application/json" id="cfplan-data">(.*?)</script>', text, re.S)
    expect(island is not None, html + ": no data island")
    data = json.loads(island.group(1))
    got = [[p for p in t.get("pieces", [])] for t in data["trajectories"]]
    expect(len(got) == len(expected_pieces), f"{html}: {len(got)} trajectories in the island, expected {len(expected_pieces)}")
    for g, e in zip(got, expected_pieces):
        expect(len(g) == len(e), f"{html}: {len(g)} pieces, expected {len(e)}")
        for a, b in zip(g, e):
            expect(abs(a["duration"] - b["duration"]) <= 1e-12 * max(1, abs(b["duration"])), f"{html}: durations differ")
            for axis in ("x", "y", "z", "yaw"):
                ca, cb = a[axis] + [0] * (8 - len(a[axis])), b[axis] + [0] * (8 - len(b[axis]))
                for u, v in zip(ca, cb):
                    expect(abs(u - v) <= 1e-12 * max(1, abs(v)), f"{html}: {axis} coefficients differ: {u} vs {v}")
    dom = browse(browser, html, "--dump-dom")
    body = re.search(r"<body[^>]*>", dom.stdout)
    expect(body is not None, html + ": the browser returned no page:\n" + dom.stderr[-2000:])
    tag = body.group(0)
    rendered = re.search(r'data-cfplan-rendered="(\w+)"', tag)
    expect(rendered and rendered.group(1) in ("webgl", "fallback"), html + ": the scene script did not finish: " + tag)
    expect('data-cfplan-errors="0"' in tag, html + ": errors on the page: " + tag)
    expect('data-cfplan-resources="0"' in tag, html + ": the page fetched resources: " + tag)
    expect("Uncaught" not in dom.stderr, html + ": uncaught error:\n" + "\n".join(l for l in dom.stderr.splitlines() if "Uncaught" in l))
    shot = html + ".png"
    browse(browser, html, "--screenshot=" + shot)
    expect(os.path.exists(shot), html + ": no screenshot")
    rows, channels = png_pixels(shot)
    colours = set()
    for row in rows[::7]:
        for x in range(0, len(row), channels * 7):
            colours.add(row[x:x + 3])
    expect(len(colours) > 20, f"{html}: the screenshot is blank ({len(colours)} colours)")
    print(f"ok {os.path.basename(html)}: {rendered.group(1)}, {len(colours)} colours sampled, {sum(len(p) for p in got)} pieces")


def csv_pieces(path):
    pieces = []
    for line in open(path):
        cells = line.strip().split(",")
        try:
            values = [float(c) for c in cells if c != ""]
        except ValueError:
            continue
        pieces.append({"duration": values[0], "x": values[1:9], "y": values[9:17], "z": values[17:25], "yaw": values[25:33]})
    return pieces


def main():
    cfplan, source = sys.argv[1], sys.argv[2]
    browser = chromium()
    if not browser:
        print("SKIPPED: Chromium is not installed (apt-get install chromium); the HTML reports were not opened")
        return SKIP
    work = tempfile.mkdtemp(prefix="cfplan-browser-")
    try:
        # 1. a solved mission with obstacles writes NAME.report.html beside its outputs
        r = run([cfplan, "solve", "--quiet", os.path.join(source, "missions", "narrow_gap.yaml"), "-o", os.path.join(work, "gap")])
        expect(r.returncode == 0, "solve failed: " + r.stderr)
        solved = json.load(open(os.path.join(work, "gap", "narrow-gap.json")))
        check_page(browser, os.path.join(work, "gap", "narrow-gap.report.html"), [solved["pieces"]])
        # 2. Crazyswarm's figure-8 CSV with cfplan plot
        csv = os.path.join(source, "tests", "data", "figure8_cfplan.csv")
        html = os.path.join(work, "figure8.html")
        r = run([cfplan, "plot", csv, "-o", html])
        expect(r.returncode == 0, "plot failed: " + r.stderr)
        check_page(browser, html, [csv_pieces(csv)])
        # 3. a batch check: the failing file first
        fast = os.path.join(work, "gap", "narrow-gap.csv")
        batch = os.path.join(work, "batch.html")
        r = run([cfplan, "check", "--quiet", fast, csv, "--report", batch, "--limit", "velocity=0.2"])
        expect(r.returncode == 1, f"check exit {r.returncode}: {r.stderr}")
        check_page(browser, batch, [solved["pieces"], csv_pieces(csv)])
        data = json.loads(re.search(r'id="cfplan-data">(.*?)</script>', open(batch).read(), re.S).group(1))
        expect(data["trajectories"][0]["status"] == "infeasible", "the batch report does not put the failing file first")
        # 4. a static SVG for READMEs
        svg = os.path.join(work, "figure8.svg")
        r = run([cfplan, "plot", "--mission", os.path.join(source, "missions", "figure8.yaml"), csv, "-o", svg])
        expect(r.returncode == 0, "plot -o svg failed: " + r.stderr)
        root = ET.parse(svg).getroot()
        expect(root.tag.endswith("svg") and len(root.findall(".//{http://www.w3.org/2000/svg}polyline")) > 5, "the SVG has no curves")
        print("ok figure8.svg")
        # 5. a fleet: every drone in its own colour, named in the legend, the closest approach marked
        k = [0, 0, 0, 0, 35, -84, 70, -20]
        def move(name, start, end, duration=5.0):
            cells = [duration]
            for a in range(3):
                d = end[a] - start[a]
                cells += [start[a] if i == 0 else d * k[i] / duration ** i for i in range(8)]
            cells += [0.0] * 8
            header = "duration," + ",".join(f"{a}^{i}" for a in ("x", "y", "z", "yaw") for i in range(8))
            path = os.path.join(work, name)
            with open(path, "w") as f:
                f.write(header + "\n" + ",".join(repr(float(c)) for c in cells) + "\n")
            return path
        drones = [move("cf1.csv", (-1, 0, 1), (1, 0, 1)), move("cf2.csv", (0, -1, 1.3), (0, 1, 1.3)), move("cf3<!--<script>.csv", (2, 2, 1), (2, 3, 1))]
        fleet = os.path.join(work, "fleet.html")
        r = run([cfplan, "check", "--quiet", "--fleet", *drones, "--report", fleet])
        expect(r.returncode == 1, f"check --fleet exit {r.returncode}: {r.stderr}")
        check_page(browser, fleet, [csv_pieces(d) for d in drones])
        data = json.loads(re.search(r'id="cfplan-data">(.*?)</script>', open(fleet).read(), re.S).group(1))
        marked = [t["label"] for t in data["trajectories"] if any(m["kind"] == "closest_approach" for m in t["markers"])]
        expect(sorted(marked) == sorted(drones[:2]), f"the closest approach is marked on {marked}, expected the first two drones")
        dom = browse(browser, fleet, "--dump-dom").stdout
        entries = re.findall(r'<span class="legend-trajectory" style="color: ([^;"]+);?">(.*?)</span>', dom)
        expect(len(entries) == 3, f"{len(entries)} legend entries for 3 drones: {entries}")
        expect(len({c for c, _ in entries}) == 3, f"the drones share colours: {entries}")
        # The third file's name is hostile (an HTML comment and a script tag): the page still renders and names it.
        expect(all(d in html_text.unescape(label) for d, (_, label) in zip(drones, entries)), f"the legend does not name the files: {entries}")
        print("ok fleet.html: 3 drones, 3 colours, closest approach marked")
    except Failure as f:
        print("FAILED:", f)
        return 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
