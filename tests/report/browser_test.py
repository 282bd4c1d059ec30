#!/usr/bin/env python3
"""The HTML reports in a real browser: Debian's Chromium, headless and offline (name
resolution and the proxy point nowhere). For a solved mission, a Crazyswarm figure-8 CSV
drawn by `cfplan plot`, a batch `cfplan check --report`, a fleet and a mission whose ids are
hostile (HTML comments, script tags, quotes, unicode), it checks that the page runs without
errors, fetches nothing, renders a screenshot that is not blank, and that its data island
holds exactly the trajectories it was given. A probe script appended to a copy of each page
then reads the page as a person would: the legend (one entry a meaning, pairwise distinct
colours, the swatches painted in them, and those colours found in the screenshot's 3-D
view), the floor grid's and the profiles' ticks (round values, labelled axes with units),
the speed colour bar (0 to the velocity limit, in m/s), the time slider (it moves the
position marker to where the trajectory is, computed here from the island's polynomials,
and every profile's cursor), and the hover names (3-D and profiles). The SVG pictures
(`plot -o FILE.svg`, one file and several) carry both views at one scale, ticks in metres,
a legend naming each file with its verdict, and every file's profiles. Exits 77 (skipped)
when Chromium is not installed.

    browser_test.py CFPLAN_BINARY SOURCE_DIR
"""
import html as html_text
import json
import math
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


PROBE = r"""
<script>
(function () {
  var out = {};
  try {
    var api = window.cfplanReport || {};
    var data = JSON.parse(document.getElementById("cfplan-data").textContent);
    var all = function (q, root) { return Array.prototype.slice.call((root || document).querySelectorAll(q)); };
    out.rendered = document.body.getAttribute("data-cfplan-rendered");
    out.legend = all("#legend .legend-entry").map(function (e) {
      return { key: e.getAttribute("data-meaning"), colour: e.getAttribute("data-colour"), text: e.textContent,
               swatch: getComputedStyle(e.querySelector(".swatch")).backgroundColor };
    });
    out.files = all("#legend .legend-file").map(function (e) {
      var t = e.querySelector(".legend-trajectory");
      return { text: t.textContent, status: e.getAttribute("data-status"), verdict: e.querySelector("a").textContent,
               colour: t.getAttribute("data-colour"), painted: getComputedStyle(t).color };
    });
    var bar = document.getElementById("speed-bar");
    out.speedbar = bar ? { limit: Number(bar.getAttribute("data-limit")), ticks: all("text.tick", bar).map(function (t) { return t.textContent; }),
                           bins: all("rect.speed-bin", bar).map(function (r) { return r.getAttribute("fill"); }), title: bar.querySelector("text").textContent } : null;
    out.profiles = all("svg.profile").map(function (svg) {
      return { item: svg.getAttribute("data-item"), chart: svg.getAttribute("data-chart"),
               ticks: all("text.tick", svg).map(function (t) { return t.textContent; }),
               axes: all("text.axis-label", svg).map(function (t) { return t.textContent; }) };
    });
    var slider = document.getElementById("time-slider"), readout = document.getElementById("time-readout");
    var T = Number(slider.max);
    out.duration = T;
    out.slider = [0, 0.37 * T, 0.81 * T].map(function (t) {
      slider.value = String(t);
      slider.dispatchEvent(new Event("input"));
      var cursors = all('svg.profile[data-item="0"]').map(function (svg) {
        var c = svg.querySelector("line.cursor");
        return { x: Number(c.getAttribute("x1")), visible: c.getAttribute("visibility"), x0: Number(svg.getAttribute("data-x0")),
                 x1: Number(svg.getAttribute("data-x1")), t1: Number(svg.getAttribute("data-t1")) };
      });
      return { t: Number(slider.value), readout_t: Number(readout.getAttribute("data-t")), readout: JSON.parse(readout.getAttribute("data-position") || "null"),
               marker: api.markerPosition ? api.markerPosition(0) : null, cursors: cursors, text: readout.textContent };
    });
    var tip = document.getElementById("tooltip");
    api.setTime && api.setTime(0);
    var wps = (data.mission && data.mission.waypoints) || [];
    if (api.project && wps.length) {
      out.hover3d = wps.map(function (w) {
        var p = api.project(w.position);
        var canvas = document.querySelector("#scene canvas");
        canvas.dispatchEvent(new MouseEvent("mousemove", { clientX: p.x, clientY: p.y, bubbles: true }));
        return { id: w.id, shown: !tip.hidden, text: tip.textContent };
      });
    }
    var svg = document.querySelector('svg.profile[data-item="0"]');
    if (svg) {
      var r = svg.getBoundingClientRect();
      svg.dispatchEvent(new MouseEvent("mousemove", { clientX: r.left + 0.5 * r.width, clientY: r.top + 0.5 * r.height, bubbles: true }));
      out.hoverProfile = { shown: !tip.hidden, text: tip.textContent, t: Number(readout.getAttribute("data-t")), slider: Number(slider.value) };
    }
    out.scale = api.scale ? api.scale() : null;
    // The legs' exact curves: the lines of the 3-D "legs" layer, and the legend's entry.
    var legs = api.layers && api.layers.legs;
    out.legLines = legs ? legs.children.map(function (l) { return l.geometry.attributes.position.count; }) : [];
    out.legLegend = all('#legend .legend-line[data-meaning="leg"]').length;
  } catch (e) { out.error = String(e) + " " + e.stack; }
  document.body.setAttribute("data-probe", JSON.stringify(out));
})();
</script>
"""


def probe(browser, html):
    """Runs PROBE in a copy of the page and returns what it read."""
    text = open(html, encoding="utf-8").read()
    at = text.rindex("</body>")
    copy = html + ".probe.html"
    with open(copy, "w", encoding="utf-8") as f:
        f.write(text[:at] + PROBE + text[at:])
    dom = browse(browser, copy, "--dump-dom").stdout
    found = re.search(r'data-probe="([^"]*)"', dom)
    expect(found is not None, html + ": the probe did not run")
    out = json.loads(html_text.unescape(found.group(1)))
    expect("error" not in out, html + ": the probe failed: " + out.get("error", ""))
    return out


def rgb(colour):
    """#rrggbb or rgb(r, g, b) to a tuple."""
    if colour.startswith("#"):
        return tuple(int(colour[i:i + 2], 16) for i in (1, 3, 5))
    return tuple(int(float(v)) for v in re.findall(r"[\d.]+", colour)[:3])


def distance(a, b):
    return sum((u - v) ** 2 for u, v in zip(rgb(a), rgb(b))) ** 0.5


def round_ticks(values, what):
    """Ticks on multiples of 1, 2, 2.5 or 5 times a power of ten, evenly spaced."""
    expect(len(values) >= 2, f"{what}: {len(values)} ticks")
    step = values[1] - values[0]
    expect(step > 0, f"{what}: ticks not ascending: {values}")
    for a, b in zip(values, values[1:]):
        expect(abs((b - a) - step) <= 1e-6 * step, f"{what}: uneven ticks {values}")
    mantissa = step / 10 ** math.floor(math.log10(step) + 1e-9)
    expect(any(abs(mantissa - m) < 1e-6 for m in (1, 2, 2.5, 5)), f"{what}: step {step} is not round ({values})")
    for v in values:
        expect(abs(v / step - round(v / step)) < 1e-6, f"{what}: tick {v} is not a multiple of {step}")


def evaluate(pieces, t):
    """The position at t of a cfplan trajectory object, independently of the page."""
    t0 = 0.0
    for k, p in enumerate(pieces):
        if t <= t0 + p["duration"] or k == len(pieces) - 1:
            u = min(t - t0, p["duration"])
            return [sum(c * u ** i for i, c in enumerate(p[a])) for a in ("x", "y", "z")]
        t0 += p["duration"]


def check_pictures(browser, html, expect_meanings=(), files=None, hostile_ids=()):
    """What a person reads: legend, distinct colours, ticks, colour bar, slider, hover."""
    data = json.loads(re.search(r'id="cfplan-data">(.*?)</script>', open(html, encoding="utf-8").read(), re.S).group(1))
    out = probe(browser, html)
    name = os.path.basename(html)
    # The legend: the meanings drawn, each in a colour of its own, the swatch painted in it.
    keys = [e["key"] for e in out["legend"]]
    for k in expect_meanings:
        expect(k in keys, f"{name}: no legend entry for {k}: {keys}")
    for e in out["legend"]:
        expect(distance(e["colour"], e["swatch"]) < 1, f"{name}: the swatch of {e['key']} is painted {e['swatch']}, not {e['colour']}")
    colours = data["palette"]["meanings"]
    expect(len(colours) >= 10, f"{name}: {len(colours)} meanings in the palette")
    for a in colours:
        for b in colours:
            if a < b:
                expect(distance(colours[a], colours[b]) >= 60, f"{name}: {a} {colours[a]} and {b} {colours[b]} look alike")
    # The pairs the issue named: priority 1 and violations, priority 2 and minimum clearance, start and blob.
    for a, b in (("waypoint_1", "violation"), ("waypoint_2", "min_clearance"), ("start", "blob")):
        expect(distance(colours[a], colours[b]) >= 100, f"{name}: {a} and {b} share a colour")
    # Files: each named, with its verdict, in a colour of its own.
    if files is not None:
        expect(len(out["files"]) == len(files), f"{name}: {len(out['files'])} files in the legend, expected {len(files)}: {out['files']}")
        for label, status in files:
            entry = next((e for e in out["files"] if e["text"] == "\u25a0 " + label), None)
            expect(entry is not None, f"{name}: the legend does not name {label!r}: {[e['text'] for e in out['files']]}")
            expect(entry["status"] == status and entry["verdict"] == status, f"{name}: {label} is {entry['verdict']}, expected {status}")
            expect(distance(entry["colour"], entry["painted"]) < 1, f"{name}: {label} is painted {entry['painted']}, not {entry['colour']}")
        fc = [e["colour"] for e in out["files"]]
        expect(all(distance(a, b) >= 50 for i, a in enumerate(fc) for b in fc[i + 1:]), f"{name}: files share colours: {fc}")
        items = {p["item"] for p in out["profiles"]}
        expect(items == {str(i) for i in range(len(files))}, f"{name}: profiles for items {sorted(items)}, expected every file's")
    else:
        # One trajectory: coloured by speed, the colour bar from 0 to the velocity limit in m/s.
        bar = out["speedbar"]
        expect(bar is not None, f"{name}: no speed colour bar")
        limit = data["palette"]["speed_limit_mps"]
        expect(abs(bar["limit"] - limit) < 1e-9, f"{name}: the colour bar ends at {bar['limit']}, the limit is {limit}")
        expect("m/s" in bar["title"], f"{name}: the colour bar is not labelled in m/s: {bar['title']}")
        ticks = [float(t) for t in bar["ticks"]]
        round_ticks(ticks, name + " colour bar")
        expect(ticks[0] == 0 and abs(ticks[-1] - limit) <= (ticks[1] - ticks[0]), f"{name}: colour bar ticks {ticks} for the limit {limit}")
        expect(len(set(bar["bins"])) == len(bar["bins"]) >= 16, f"{name}: the colour bar has {len(set(bar['bins']))} colours")
    # Axes: the floor grid and the 3-D axes on round values in metres, one step for all.
    frame = data["frame"]
    for axis in ("x", "y", "z"):
        round_ticks(frame["ticks"][axis], f"{name} 3-D {axis} axis")
        expect(abs(frame["ticks"][axis][1] - frame["ticks"][axis][0] - frame["step_m"]) < 1e-9, f"{name}: the {axis} axis has its own step")
        expect(len(frame["labels"][axis]) == len(frame["ticks"][axis]), f"{name}: {axis} ticks without labels")
    if data["mission"]["workspace"]:
        expect(frame["floor_z"] == data["mission"]["workspace"]["min"][2], f"{name}: the floor is not the workspace's")
    if out["scale"] is not None:
        expect(out["scale"] == [1, 1, 1, 1, 1, 1], f"{name}: the scene is stretched: {out['scale']}")
    # Profiles: round ticks, time in seconds, every value axis with its unit; x, y, z and yaw among them.
    expect(out["profiles"], f"{name}: no profiles")
    for p in out["profiles"]:
        values = [float(t) for t in p["ticks"]]
        # The time ticks come after the value ticks; split where the sequence restarts.
        split = next(i for i in range(1, len(values)) if values[i] < values[i - 1])
        round_ticks(values[:split], f"{name} {p['chart']} values")
        round_ticks(values[split:], f"{name} {p['chart']} time")
        expect(values[split] == 0, f"{name} {p['chart']}: time does not start at 0")
        expect("time (s)" in p["axes"] and any(re.search(r"\(.+\)", a) for a in p["axes"] if a != "time (s)"),
               f"{name} {p['chart']}: axes labelled {p['axes']}")
    charts = {p["chart"] for p in out["profiles"]}
    expect({"position", "yaw", "speed"} <= charts, f"{name}: charts {sorted(charts)}")
    # The slider moves the position marker to the trajectory's position, and the cursors.
    pieces = data["trajectories"][0]["pieces"]
    previous = None
    for s in out["slider"]:
        want = evaluate(pieces, s["t"])
        expect(abs(s["readout_t"] - s["t"]) < 1e-9, f"{name}: the readout shows t = {s['readout_t']}, the slider {s['t']}")
        expect(max(abs(a - b) for a, b in zip(s["readout"], want)) < 1e-6, f"{name}: at t = {s['t']} the readout says {s['readout']}, expected {want}")
        if out["rendered"] == "webgl":
            expect(max(abs(a - b) for a, b in zip(s["marker"], want)) < 1e-6, f"{name}: at t = {s['t']} the marker is at {s['marker']}, expected {want}")
        for c in s["cursors"]:
            expect(c["visible"] == "visible", f"{name}: a profile's cursor is hidden")
            x = c["x0"] + (c["x1"] - c["x0"]) * min(1.0, s["t"] / c["t1"])
            expect(abs(c["x"] - x) < 1e-6, f"{name}: a cursor is at {c['x']}, expected {x} for t = {s['t']}")
        if previous is not None:
            expect(s["marker"] != previous["marker"] or out["rendered"] != "webgl", f"{name}: the marker did not move")
            expect(all(a["x"] >= b["x"] for a, b in zip(s["cursors"], previous["cursors"])) and
                   any(a["x"] > b["x"] for a, b in zip(s["cursors"], previous["cursors"])), f"{name}: the cursors did not move")
        previous = s
    # Hover: a profile names the time under the mouse (and moves the slider there).
    hp = out.get("hoverProfile")
    expect(hp and hp["shown"] and "t = " in hp["text"] and abs(hp["t"] - hp["slider"]) < 1e-9 and hp["t"] > 0,
           f"{name}: hovering over a profile shows {hp}")
    # In 3-D, a waypoint under the mouse is named (unless something stands in front of it).
    if out["rendered"] == "webgl" and out.get("hover3d"):
        named = [h for h in out["hover3d"] if h["shown"] and h["id"] in h["text"]]
        expect(len(named) >= max(1, len(out["hover3d"]) // 2), f"{name}: hovering over waypoints named {out['hover3d']}")
        for hid in hostile_ids:
            expect(any(h["id"] == hid and h["shown"] and hid in h["text"] for h in out["hover3d"]), f"{name}: the id {hid!r} is not named on hover")
    # The meanings' colours are on the screen: unlit markers are drawn in exactly their colour.
    if out["rendered"] == "webgl":
        rows, channels = png_pixels(html + ".png")
        seen = set()
        for row in rows[:700]:
            for x in range(0, len(row), channels):
                seen.add(row[x:x + 3])
        for e in out["legend"]:
            if e["key"] in ("start", "finish", "position", "waypoint_4"):
                continue  # may hide under the position marker; white is the background's neighbour
            want = rgb(e["colour"])
            expect(any(max(abs(p[i] - want[i]) for i in range(3)) <= 3 for p in seen), f"{name}: {e['key']} {e['colour']} is not on the screen")
    print(f"ok {name}: legend {keys}, {len(out['profiles'])} profiles, slider and hover linked")
    return out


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


SVG_NS = "{http://www.w3.org/2000/svg}"


def check_svg(path, files=None, workspace=None):
    """A static picture: both views at one scale with ticks in metres, a legend, the profiles."""
    name = os.path.basename(path)
    root = ET.parse(path).getroot()
    expect(root.tag == SVG_NS + "svg", f"{name}: not an SVG")
    expect(len(root.findall(".//" + SVG_NS + "polyline")) > 5, f"{name}: the SVG has no curves")
    views = [g for g in root.iter(SVG_NS + "g") if g.get("class") == "view"]
    expect([v.get("data-view") for v in views] == ["top", "side"], f"{name}: views {[v.get('data-view') for v in views]}")
    expect(views[0].get("data-scale") == views[1].get("data-scale"), f"{name}: the views have scales of their own")
    for v in views:
        ticks = [float(t.text) for t in v.iter(SVG_NS + "text") if t.get("class") == "tick"]
        split = next(i for i in range(1, len(ticks)) if ticks[i] < ticks[i - 1])
        round_ticks(ticks[:split], f"{name} {v.get('data-view')} horizontal")
        round_ticks(ticks[split:], f"{name} {v.get('data-view')} vertical")
        expect(ticks[1] - ticks[0] == ticks[split + 1] - ticks[split], f"{name}: the {v.get('data-view')} view's axes have steps of their own")
        labels = [t.text for t in v.iter(SVG_NS + "text") if t.get("class") == "axis-label"]
        expect(labels == ["x (m)", "y (m)" if v.get("data-view") == "top" else "z (m)"], f"{name}: axis labels {labels}")
    if workspace:
        # Equal aspect: the workspace's outline has the proportions of the room.
        lo, hi = workspace
        for v, b in zip(views, (1, 2)):
            rect = next(r for r in v.iter(SVG_NS + "rect") if (r.find(SVG_NS + "title") is not None and r.find(SVG_NS + "title").text == "workspace"))
            w, h = float(rect.get("width")), float(rect.get("height"))
            expect(abs(w / h - (hi[0] - lo[0]) / (hi[b] - lo[b])) < 0.01, f"{name}: the workspace is drawn {w} x {h} in the {v.get('data-view')} view")
    legend = next(g for g in root.iter(SVG_NS + "g") if g.get("class") == "legend")
    entries = [g for g in legend.iter(SVG_NS + "g") if g.get("class") in ("legend-entry", "legend-file")]
    expect(entries, f"{name}: an empty legend")
    colours = [g.get("data-colour") for g in entries]
    expect(len(set(colours)) == len(colours), f"{name}: legend entries share colours: {colours}")
    profiles = [s for s in root.iter(SVG_NS + "svg") if s.get("class") == "profile"]
    charts = {s.get("data-chart") for s in profiles}
    for p in profiles:
        expect(any(t.text == "time (s)" for t in p.iter(SVG_NS + "text")), f"{name}: a profile without its time axis")
    if files is None:
        expect(any(g.get("class") == "speed-bar" for g in legend.iter(SVG_NS + "svg")), f"{name}: no speed colour bar")
        expect({"position", "yaw", "speed"} <= charts, f"{name}: charts {sorted(charts)}")
    else:
        named = [g for g in entries if g.get("class") == "legend-file"]
        expect(len(named) == len(files), f"{name}: {len(named)} files in the legend, expected {len(files)}")
        texts = sorted("".join(g.itertext()) for g in named)
        expect(texts == sorted(f"{label}: {status}" for label, status in files), f"{name}: the legend says {texts}, expected {files}")
        expect({"x", "y", "z", "yaw", "speed"} <= charts, f"{name}: charts {sorted(charts)}")
        speed = next(p for p in profiles if p.get("data-chart") == "speed")
        titles = [t.text for t in speed.iter(SVG_NS + "title")]
        for label, _ in files:
            expect(any(t.startswith(label + ": speed") for t in titles), f"{name}: no speed profile of {label}: {titles}")
    print(f"ok {name}: two views at one scale, legend of {len(entries)}, {len(profiles)} profiles")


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
        check_pictures(browser, os.path.join(work, "gap", "narrow-gap.report.html"), ("waypoint_1", "start", "min_clearance", "position"))
        # 2. Crazyswarm's figure-8 CSV with cfplan plot
        csv = os.path.join(source, "tests", "data", "figure8_cfplan.csv")
        html = os.path.join(work, "figure8.html")
        r = run([cfplan, "plot", csv, "-o", html])
        expect(r.returncode == 0, "plot failed: " + r.stderr)
        check_page(browser, html, [csv_pieces(csv)])
        check_pictures(browser, html, ("position",))
        # 3. a batch check: the failing file first
        fast = os.path.join(work, "gap", "narrow-gap.csv")
        batch = os.path.join(work, "batch.html")
        r = run([cfplan, "check", "--quiet", fast, csv, "--report", batch, "--limit", "velocity=0.2"])
        expect(r.returncode == 1, f"check exit {r.returncode}: {r.stderr}")
        check_page(browser, batch, [solved["pieces"], csv_pieces(csv)])
        check_pictures(browser, batch, ("violation", "position"), files=[(fast, "infeasible"), (csv, "infeasible")])
        data = json.loads(re.search(r'id="cfplan-data">(.*?)</script>', open(batch).read(), re.S).group(1))
        expect(data["trajectories"][0]["status"] == "infeasible", "the batch report does not put the failing file first")
        # 4. a mission with legs: the exact curve of each drawn in 3-D, named in the legend
        r = run([cfplan, "solve", "--quiet", os.path.join(source, "missions", "shelf_scan.yaml"), "-o", os.path.join(work, "legs")])
        expect(r.returncode == 0, "solve shelf_scan failed: " + r.stderr)
        legs_html = os.path.join(work, "legs", "shelf_scan.report.html")
        legs_json = json.load(open(os.path.join(work, "legs", "shelf_scan.json")))
        check_page(browser, legs_html, [legs_json["pieces"]])
        out = probe(browser, legs_html)
        expect(len(out["legLines"]) == 2 and min(out["legLines"]) >= 50, f"legs: exact curves drawn {out['legLines']}, expected 2 of >= 50 points")
        expect(out["legLegend"] == 1, "legs: no legend entry for the exact curves")
        # 5. static SVGs for READMEs: one file with its mission, then a batch of two
        svg = os.path.join(work, "figure8.svg")
        mission8 = os.path.join(source, "missions", "figure8.yaml")
        r = run([cfplan, "plot", "--mission", mission8, csv, "-o", svg])
        expect(r.returncode == 0, "plot -o svg failed: " + r.stderr)
        check_svg(svg, files=None, workspace=((-2, -2, 0), (2, 2, 2)))
        svg2 = os.path.join(work, "two.svg")
        r = run([cfplan, "check", "--quiet", fast, csv, "--report", svg2, "--limit", "velocity=0.2"])
        expect(r.returncode == 1, f"check --report svg exit {r.returncode}: {r.stderr}")
        check_svg(svg2, files=[(fast, "infeasible"), (csv, "infeasible")])
        svg3 = os.path.join(work, "plot2.svg")
        r = run([cfplan, "plot", fast, csv, "-o", svg3])
        expect(r.returncode == 0, "plot of two files failed: " + r.stderr)
        check_svg(svg3, files=[(fast, "feasible"), (csv, "feasible")])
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
        # The third file's name is hostile (an HTML comment and a script tag): the page still renders and names it.
        check_pictures(browser, fleet, ("closest_approach", "position"), files=[(d, "feasible") for d in drones])  # each file flies; the pair does not
        # 6. a mission whose ids are hostile: the page renders, names them in the legend's place and on hover
        hostile = ["</script><b>x", "<!--<script>", "q\"uote'd & <amp>", "wäy–point ✈ π", "a</SCRIPT >"]
        mission = os.path.join(work, "hostile.yaml")
        with open(mission, "w", encoding="utf-8") as f:
            f.write("cfplan: 1\nname: \"<!--<script>hostile</script>\"\nvehicle: cf21\nworkspace: {min: [-2, -2, 0], max: [2, 2, 2]}\n"
                    "start: {position: [0, 0, 1.0]}\nwaypoints:\n")
            for k, wid in enumerate(hostile):
                f.write(f"  - {{id: {json.dumps(wid)}, position: [{-1.5 + 0.75 * k}, {0.4 * (k % 2) - 0.2}, {0.6 + 0.2 * k}], priority: {1 + k % 3}}}\n")
            f.write("obstacles:\n  - {id: \"</script>box\", box: {center: [0, 1.2, 0.5], size: [0.4, 0.4, 1.0]}}\n")
        hostile_html = os.path.join(work, "hostile.html")
        r = run([cfplan, "plot", "--mission", mission, csv, "-o", hostile_html])
        expect(r.returncode == 0, "plot --mission hostile.yaml failed: " + r.stderr + r.stdout)
        check_page(browser, hostile_html, [csv_pieces(csv)])
        check_pictures(browser, hostile_html, ("waypoint_1", "waypoint_2", "waypoint_3", "start"), hostile_ids=hostile)
        data = json.loads(re.search(r'id="cfplan-data">(.*?)</script>', open(hostile_html, encoding="utf-8").read(), re.S).group(1))
        expect([w["id"] for w in data["mission"]["waypoints"]] == hostile, "the island does not hold the hostile ids as they are")
        print("ok fleet.html: 3 drones, 3 colours, closest approach marked")
        print("ok hostile.html: hostile ids rendered and named")
    except Failure as f:
        print("FAILED:", f)
        return 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
