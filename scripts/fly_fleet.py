#!/usr/bin/env python3
"""Fly a cfplan fleet manifest (NAME.fleet.json): the upload and start sequence, or a program.

`cfplan solve` on a fleet mission writes one trajectory per drone (NAME.DRONE.poly4d, .csv,
...) and NAME.fleet.json, which says which file each drone flies, its group mask and its
start delay after the one broadcast start. The separation certificate holds for exactly
that timing: every drone starts its trajectory start_delay_s after the common start, at
the manifest's timescale, in absolute coordinates (relative=False).

    fly_fleet.py out/fleet/fleet.fleet.json                      the sequence, as text
    fly_fleet.py out/fleet/fleet.fleet.json --emit crazyswarm2   a Crazyswarm2 script
    fly_fleet.py out/fleet/fleet.fleet.json --emit cflib --uri cf1=radio://0/80/2M/E7E7E7E701 ...

The sequence, whatever the host:
  1. upload: each drone gets its own trajectory under id 1 (Crazyswarm2: uploadTrajectory
     of the drone's CSV; cflib: its poly4d pieces into the trajectory memory, then
     define_trajectory).
  2. groups: the drones that start at the same moment share a group bit, so that one
     broadcast startTrajectory(groupMask=...) starts them together. The manifest's masks
     are kept when they already select exactly the drones of each start; otherwise each
     start gets its own bit (setGroupMask before take-off; at most 8 distinct starts).
     Never mask 0, which would start every Crazyflie the host knows.
  3. take-off to each drone's first point, straight up from its pad, then goTo it.
  4. start: at t = 0 the drones without delay, at t = d those delayed by d, one broadcast
     per distinct delay (cflib: start_trajectory on each drone of that start).
  5. land after the last drone's trajectory has ended.

Standard library only. Exit 2 with a message naming the manifest and field when it cannot
be flown this way (a drone whose file is a blob sequence: fly it with fly_manifest.py).
"""

import argparse
import csv
import json
import os
import struct
import sys

POLY4D_PIECE = struct.Struct("<33f")  # x, y, z, yaw: 8 ascending coefficients each; duration
TRAJECTORY_ID = 1


class ManifestError(Exception):
    pass


def field(doc, key, where, kind):
    if key not in doc:
        raise ManifestError(f"{where}.{key}: missing")
    value = doc[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise ManifestError(f"{where}.{key}: expected {kind.__name__}, got {value!r}")
    return value


def first_point(folder, drone):
    """The drone's trajectory at t = 0 (x, y, z, yaw), from its CSV or its poly4d file."""
    files = drone["files"]
    if "csv" in files:
        with open(os.path.join(folder, files["csv"]), newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].strip().lower().startswith("duration")]
        if not rows:
            raise ManifestError(f"{files['csv']}: no piece")
        row = [float(v) for v in rows[0]]
        return row[1], row[9], row[17], row[25]
    if "poly4d" in files:
        with open(os.path.join(folder, files["poly4d"]), "rb") as f:
            piece = f.read(POLY4D_PIECE.size)
        if len(piece) < POLY4D_PIECE.size:
            raise ManifestError(f"{files['poly4d']}: no piece")
        p = POLY4D_PIECE.unpack(piece)
        return p[0], p[8], p[16], p[24]
    raise ManifestError(f"drone {drone['id']}: files: neither csv nor poly4d, which this script reads")


def load(path):
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise ManifestError(f"cannot read: {e}")
    if doc.get("format") != "cfplan-fleet-manifest":
        raise ManifestError("format: expected 'cfplan-fleet-manifest' (a fleet manifest written by cfplan solve)")
    folder = os.path.dirname(os.path.abspath(path))
    drones = []
    for k, d in enumerate(field(doc, "drones", "", list)):
        where = f"drones[{k}]"
        files = field(d, "files", where, dict)
        fly = field(d, "fly", where, str)
        if fly not in files:
            raise ManifestError(f"{where}.fly: '{fly}' is not among its files")
        for name in files.values():
            if name.endswith(".manifest.json"):
                raise ManifestError(f"{where}.files: {name} is a blob sequence; fly that drone with scripts/fly_manifest.py")
        drone = {
            "id": field(d, "id", where, str),
            "files": files,
            "fly": fly,
            "group_mask": field(d, "group_mask", where, int) if "group_mask" in d else 0,
            "delay": field(d, "start_delay_s", where, float) if "start_delay_s" in d else 0.0,
            "timescale": field(d, "timescale", where, float) if "timescale" in d else 1.0,
        }
        if "offset_m" in d or "start_position_m" in d:
            raise ManifestError(f"{where}: a relative start (offset_m / start_position_m); this script flies absolute plans only")
        if drone["delay"] < 0 or drone["timescale"] <= 0:
            raise ManifestError(f"{where}: expected start_delay_s >= 0 and timescale > 0")
        drone["start"] = first_point(folder, drone)
        drone["duration"] = flight_duration(folder, drone)
        drones.append(drone)
    if not drones:
        raise ManifestError("drones: empty")
    return folder, drones


def flight_duration(folder, drone):
    files = drone["files"]
    if "csv" in files:
        with open(os.path.join(folder, files["csv"]), newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].strip().lower().startswith("duration")]
        return sum(float(r[0]) for r in rows) * drone["timescale"]
    with open(os.path.join(folder, files["poly4d"]), "rb") as f:
        data = f.read()
    pieces = [POLY4D_PIECE.unpack_from(data, o) for o in range(0, len(data) - POLY4D_PIECE.size + 1, POLY4D_PIECE.size)]
    return sum(p[32] for p in pieces) * drone["timescale"]


def starts(drones):
    """The distinct starts: (delay, timescale) -> drones, and a group mask for each."""
    groups = {}
    for d in drones:
        groups.setdefault((d["delay"], d["timescale"]), []).append(d)
    ordered = sorted(groups.items())
    # The manifest's masks serve when each start's union selects its drones and no other.
    keep = all(d["group_mask"] != 0 for d in drones)
    masks = []
    for _, members in ordered:
        union = 0
        for d in members:
            union |= d["group_mask"]
        others = [d for d in drones if d not in members and d["group_mask"] & union]
        masks.append(union)
        keep = keep and not others
    if keep:
        return [(key, members, mask, False) for (key, members), mask in zip(ordered, masks)]
    # (Never mask 0, which would also start any other Crazyflie the host knows.)
    if len(ordered) > 8:
        raise ManifestError(f"drones: {len(ordered)} distinct start delays, more than the 8 group bits")
    return [(key, members, 1 << k, True) for k, (key, members) in enumerate(ordered)]


def takeoff_height(z):
    return max(z, 0.1)


def print_steps(drones, out):
    plan = starts(drones)
    for d in drones:
        x, y, z, yaw = d["start"]
        out.write(f"upload   {d['id']:<10} {d['files'][d['fly']]} as trajectory {TRAJECTORY_ID}\n")
    for key, members, mask, assigned in plan:
        if assigned:
            for d in members:
                out.write(f"group    {d['id']:<10} setGroupMask({mask})\n")
    for d in drones:
        x, y, z, yaw = d["start"]
        out.write(f"takeoff  {d['id']:<10} to z = {takeoff_height(z):.3f} m, then goTo [{x:.3f}, {y:.3f}, {z:.3f}] yaw {yaw:.3f}\n")
    end = 0.0
    for (delay, timescale), members, mask, _ in plan:
        names = ", ".join(d["id"] for d in members)
        out.write(f"t={delay:<8.3f} start    groupMask={mask} ({names}) timescale={timescale:g} relative=False\n")
        end = max(end, max(delay + d["duration"] for d in members))
    out.write(f"t={end:<8.3f} land     every drone (the last trajectory has ended)\n")


def program_header(folder, host, plan, needs):
    """The written program's docstring, and the end of the last flight (s after the first start)."""
    for (_, _), members, _, _ in plan:
        for d in members:
            if needs not in d["files"]:
                raise ManifestError(f"drone {d['id']}: files: {host} uploads the {needs} table, which the manifest does not list")
    end = max(delay + max(d["duration"] for d in members) for (delay, _), members, _, _ in plan)
    doc = f'''#!/usr/bin/env python3
"""Fly the cfplan fleet {os.path.basename(folder)!r} with {host} (written by scripts/fly_fleet.py).

The separation is certified for this timing only: every drone starts its trajectory at its
delay after the first start, in absolute coordinates. Set ctrlMel.mass / ctrlLee.mass on
board as `cfplan solve` says ("on board") before flying.
"""
'''
    return doc, end


def emit_crazyswarm2(drones, folder, out):
    plan = starts(drones)
    header, end = program_header(folder, "Crazyswarm2", plan, "csv")
    table = [(d["id"], os.path.join(folder, d["files"]["csv"]), d["start"]) for d in drones]
    starts_table = [(delay, timescale, mask, [d["id"] for d in members], assigned) for (delay, timescale), members, mask, assigned in plan]
    out.write(header)
    out.write(f'''from crazyflie_py import Crazyswarm
from crazyflie_py.uav_trajectory import Trajectory

TRAJECTORY_ID = {TRAJECTORY_ID}
DRONES = {table!r}  # (name, csv, first point x, y, z, yaw)
STARTS = {starts_table!r}  # (delay s, timescale, group mask, names, mask assigned here)
FLIGHT_END_S = {end!r}


def main():
    swarm = Crazyswarm()
    time_helper = swarm.timeHelper
    allcfs = swarm.allcfs
    cfs = {{}}
    for name, path, _ in DRONES:
        if name not in allcfs.crazyfliesByName:
            raise SystemExit(f"{{name}}: not in Crazyswarm2's crazyflies.yaml")
        cfs[name] = allcfs.crazyfliesByName[name]
        trajectory = Trajectory()
        trajectory.loadcsv(path)
        cfs[name].uploadTrajectory(TRAJECTORY_ID, 0, trajectory)
    for _, _, mask, names, assigned in STARTS:
        if assigned:
            for name in names:
                cfs[name].setGroupMask(mask)
    for name, _, (x, y, z, yaw) in DRONES:
        cfs[name].takeoff(targetHeight=max(z, 0.1), duration=2.5)
    time_helper.sleep(3.0)
    for name, _, (x, y, z, yaw) in DRONES:
        cfs[name].goTo([x, y, z], yaw, 2.0)
    time_helper.sleep(2.5)
    t0 = time_helper.time()
    for delay, timescale, mask, names, _ in STARTS:
        time_helper.sleep(max(0.0, t0 + delay - time_helper.time()))
        allcfs.startTrajectory(TRAJECTORY_ID, timescale=timescale, reverse=False, relative=False, groupMask=mask)
    time_helper.sleep(max(0.0, t0 + FLIGHT_END_S - time_helper.time()) + 1.0)
    allcfs.land(targetHeight=0.04, duration=3.0)
    time_helper.sleep(3.5)


if __name__ == "__main__":
    main()
''')


def parse_uris(items, drones):
    uris = {}
    for item in items:
        name, sep, uri = item.partition("=")
        if not sep or not uri:
            raise ManifestError(f"--uri {item}: expected NAME=radio://...")
        uris[name] = uri
    missing = [d["id"] for d in drones if d["id"] not in uris]
    if missing:
        raise ManifestError(f"--uri: no URI for {', '.join(missing)} (give --uri NAME=radio://... for each drone)")
    return uris


def emit_cflib(drones, folder, uris, out):
    plan = starts(drones)
    header, end = program_header(folder, "cflib", plan, "poly4d")
    table = {uris[d["id"]]: (d["id"], os.path.join(folder, d["files"]["poly4d"]), d["start"]) for d in drones}
    starts_table = [(delay, timescale, [uris[d["id"]] for d in members]) for (delay, timescale), members, _, _ in plan]
    out.write(header)
    out.write(f'''import struct
import time

import cflib.crtp
from cflib.crazyflie.mem import MemoryElement, Poly4D
from cflib.crazyflie.swarm import CachedCfFactory, Swarm

TRAJECTORY_ID = {TRAJECTORY_ID}
DRONES = {table!r}  # uri: (name, poly4d, first point x, y, z, yaw)
STARTS = {starts_table!r}  # (delay s, timescale, uris)
FLIGHT_END_S = {end!r}


def upload(scf, name, path, first):
    with open(path, "rb") as f:
        data = f.read()
    pieces = []
    for offset in range(0, len(data), 132):
        p = struct.unpack_from("<33f", data, offset)
        pieces.append(Poly4D(p[32], Poly4D.Poly(list(p[0:8])), Poly4D.Poly(list(p[8:16])),
                             Poly4D.Poly(list(p[16:24])), Poly4D.Poly(list(p[24:32]))))
    memory = scf.cf.mem.get_mems(MemoryElement.TYPE_TRAJ)[0]
    memory.trajectory = pieces
    if memory.write_data_sync() is False:
        raise RuntimeError(f"{{name}}: the trajectory upload failed")
    scf.cf.high_level_commander.define_trajectory(TRAJECTORY_ID, 0, len(pieces))


def take_off(scf, name, path, first):
    x, y, z, yaw = first
    scf.cf.high_level_commander.takeoff(max(z, 0.1), 2.5)
    time.sleep(3.0)
    scf.cf.high_level_commander.go_to(x, y, z, yaw, 2.0)
    time.sleep(2.5)


def start(scf, timescale, now):
    if now:
        # Absolute coordinates. Positional: cflib named it `relative`, later `relative_position`.
        scf.cf.high_level_commander.start_trajectory(TRAJECTORY_ID, timescale, False)


def land(scf):
    scf.cf.high_level_commander.land(0.04, 3.0)
    time.sleep(3.5)
    scf.cf.high_level_commander.stop()


def main():
    cflib.crtp.init_drivers()
    with Swarm(list(DRONES), factory=CachedCfFactory(rw_cache="./cache")) as swarm:
        swarm.reset_estimators()
        swarm.parallel_safe(upload, args_dict={{uri: list(v) for uri, v in DRONES.items()}})
        swarm.parallel_safe(take_off, args_dict={{uri: list(v) for uri, v in DRONES.items()}})
        t0 = time.time()
        for delay, timescale, uris in STARTS:
            time.sleep(max(0.0, t0 + delay - time.time()))
            # cflib's Swarm has no broadcast: one command per drone of this start, in parallel.
            swarm.parallel_safe(start, args_dict={{uri: [timescale, uri in uris] for uri in DRONES}})
        time.sleep(max(0.0, t0 + FLIGHT_END_S - time.time()) + 1.0)
        swarm.parallel_safe(land)


if __name__ == "__main__":
    main()
''')


def main(argv):
    parser = argparse.ArgumentParser(description="Print the upload and start sequence of a cfplan fleet manifest, or a program that flies it.")
    parser.add_argument("manifest")
    parser.add_argument("--emit", choices=["steps", "crazyswarm2", "cflib"], default="steps",
                        help="steps (default): the sequence as text; crazyswarm2 / cflib: a Python program for that host")
    parser.add_argument("--uri", action="append", default=[], metavar="NAME=URI", help="cflib: the radio URI of each drone")
    args = parser.parse_args(argv)
    try:
        folder, drones = load(args.manifest)
        if args.emit == "steps":
            print_steps(drones, sys.stdout)
        elif args.emit == "crazyswarm2":
            emit_crazyswarm2(drones, folder, sys.stdout)
        else:
            emit_cflib(drones, folder, parse_uris(args.uri, drones), sys.stdout)
    except (ManifestError, OSError, ValueError, IndexError, struct.error) as e:
        sys.stderr.write(f"fly_fleet.py: error: {args.manifest}: {e}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
