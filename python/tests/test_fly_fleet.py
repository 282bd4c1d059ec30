"""scripts/fly_fleet.py on a solved fleet: the text sequence, and the Crazyswarm2 and cflib
programs it writes, run against recording stand-ins for crazyflie_py and cflib. Every
drone uploads its own table, starts once, at its delay, in absolute coordinates, and
lands after the last flight has ended."""
import csv
import json
import shutil
import struct
import subprocess
import sys
import types

import pytest

from conftest import SOURCE_DIR, run_cli

SCRIPT = SOURCE_DIR / "scripts" / "fly_fleet.py"


def fly(*args, check=True):
    p = subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"fly_fleet.py {args} exited {p.returncode}: {p.stderr}")
    return p


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    out = tmp_path_factory.mktemp("fleet")
    _, text, _ = run_cli("solve", "--json", SOURCE_DIR / "missions" / "fleet.yaml", "-o", out)
    return out, json.loads(text)


def with_delays(fleet, tmp_path, delays):
    """A copy of the solved fleet whose manifest starts the drones at these delays."""
    out, _ = fleet
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    manifest = json.loads((copy / "fleet.fleet.json").read_text())
    for d in manifest["drones"]:
        d["start_delay_s"] = delays.get(d["id"], 0.0)
    (copy / "fleet.fleet.json").write_text(json.dumps(manifest))
    return copy / "fleet.fleet.json"


class Clock:
    def __init__(self):
        self.now = 0.0

    def time(self):
        return self.now

    def sleep(self, s):
        assert s >= 0
        self.now += s


def run_crazyswarm2(program, names):
    """Runs a written Crazyswarm2 program against stand-ins; returns the calls, timed."""
    clock, calls = Clock(), []

    class Cf:
        def __init__(self, name):
            self.name, self.mask = name, 0

        def uploadTrajectory(self, tid, offset, trajectory):
            calls.append((clock.now, "upload", self.name, tid, offset, trajectory.path))

        def setGroupMask(self, mask):
            self.mask = mask

        def takeoff(self, targetHeight, duration):
            calls.append((clock.now, "takeoff", self.name, targetHeight))

        def goTo(self, goal, yaw, duration):
            calls.append((clock.now, "goto", self.name, tuple(goal), yaw))

    class Server:
        def __init__(self):
            self.crazyfliesByName = {n: Cf(n) for n in names}

        def startTrajectory(self, tid, timescale, reverse, relative, groupMask):
            assert groupMask != 0, "mask 0 starts every Crazyflie the host knows"
            for cf in self.crazyfliesByName.values():
                if cf.mask & groupMask:
                    calls.append((clock.now, "start", cf.name, tid, timescale, relative))

        def land(self, targetHeight, duration):
            calls.append((clock.now, "land", "*", targetHeight))

    server = Server()

    class Swarm:
        def __init__(self):
            self.timeHelper, self.allcfs = clock, server

    class Trajectory:
        def loadcsv(self, path):
            self.path = path

    crazyflie_py = types.ModuleType("crazyflie_py")
    crazyflie_py.Crazyswarm = Swarm
    uav = types.ModuleType("crazyflie_py.uav_trajectory")
    uav.Trajectory = Trajectory
    saved = {k: sys.modules.get(k) for k in ("crazyflie_py", "crazyflie_py.uav_trajectory")}
    sys.modules.update({"crazyflie_py": crazyflie_py, "crazyflie_py.uav_trajectory": uav})
    try:
        namespace = {"__name__": "fleet_program"}
        exec(compile(program, "program", "exec"), namespace)
        return namespace, server, calls
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v


def crazyswarm2_calls(manifest, names, masks):
    program = fly(manifest, "--emit", "crazyswarm2").stdout
    namespace, server, calls = run_crazyswarm2(program, names)
    for name, cf in server.crazyfliesByName.items():
        cf.mask = masks[name]  # the masks set on board (crazyflies.yaml / earlier setGroupMask)
    namespace["main"]()
    return calls


def test_steps_name_every_drone_and_one_start(fleet):
    out, doc = fleet
    text = fly(out / "fleet.fleet.json").stdout
    for d in doc["drones"]:
        assert f"upload   {d['id']}" in text
    starts = [l for l in text.splitlines() if " start " in l]
    assert len(starts) == 1 and "cf1, cf2, cf3" in starts[0] and "relative=False" in starts[0]
    land = [l for l in text.splitlines() if " land " in l][0]
    assert float(land.split()[0][2:]) == pytest.approx(doc["makespan_s"], abs=1e-3)


def test_crazyswarm2_program_starts_each_drone_once_at_its_delay(fleet, tmp_path):
    manifest = with_delays(fleet, tmp_path, {"cf2": 1.5})
    doc = json.loads(manifest.read_text())
    names = [d["id"] for d in doc["drones"]]
    masks = {d["id"]: d["group_mask"] for d in doc["drones"]}
    calls = crazyswarm2_calls(manifest, names, masks)
    uploads = [c for c in calls if c[1] == "upload"]
    assert sorted(c[2] for c in uploads) == sorted(names)
    for c in uploads:  # each drone its own file
        assert c[5].endswith(f"fleet.{c[2]}.csv")
    starts = [c for c in calls if c[1] == "start"]
    assert sorted(c[2] for c in starts) == sorted(names), "every drone starts exactly once"
    t0 = min(c[0] for c in starts)
    for c in starts:
        assert c[0] - t0 == pytest.approx(1.5 if c[2] == "cf2" else 0.0)
        assert c[5] is False  # absolute coordinates
    # Take-off and goTo before any start; land after the last flight ends.
    assert max(c[0] for c in calls if c[1] in ("takeoff", "goto")) < t0
    durations = {}
    for n in names:
        with open(manifest.parent / f"fleet.{n}.csv") as f:
            durations[n] = sum(float(r[0]) for r in list(csv.reader(f))[1:])
    land = [c for c in calls if c[1] == "land"][0]
    assert land[0] - t0 >= max(durations[n] + (1.5 if n == "cf2" else 0.0) for n in names)


def test_cflib_program_uploads_the_poly4d_floats(fleet, tmp_path):
    out, doc = fleet
    uris = {d["id"]: f"radio://0/80/2M/E7E7E7E70{k}" for k, d in enumerate(doc["drones"])}
    program = fly(out / "fleet.fleet.json", "--emit", "cflib", *[f"--uri={n}={u}" for n, u in uris.items()]).stdout
    clock, calls = Clock(), []

    class Hlc:
        def __init__(self, uri):
            self.uri = uri

        def define_trajectory(self, tid, offset, n):
            calls.append(("define", self.uri, tid, offset, n))

        def takeoff(self, z, d):
            pass

        def go_to(self, *a):
            pass

        def start_trajectory(self, tid, timescale, relative):
            calls.append(("start", self.uri, clock.now, relative))

        def land(self, z, d):
            pass

        def stop(self):
            pass

    class Memory:
        def __init__(self, uri):
            self.uri, self.trajectory = uri, []

        def write_data_sync(self):
            calls.append(("write", self.uri, self.trajectory))
            return True

    class Scf:
        def __init__(self, uri):
            memory = Memory(uri)
            self.cf = types.SimpleNamespace(high_level_commander=Hlc(uri),
                                            mem=types.SimpleNamespace(get_mems=lambda kind: [memory]))

    class Swarm:
        def __init__(self, uris, factory):
            self._cfs = {u: Scf(u) for u in uris}

        def __enter__(self):
            return self

        def __exit__(self, *a):
            return False

        def reset_estimators(self):
            pass

        def parallel_safe(self, func, args_dict=None):
            for uri, scf in self._cfs.items():
                func(scf, *(args_dict[uri] if args_dict else []))

    class Poly4D:
        class Poly:
            def __init__(self, values):
                self.values = values

        def __init__(self, duration, x, y, z, yaw):
            self.duration, self.x, self.y, self.z, self.yaw = duration, x, y, z, yaw

    fake = {
        "cflib": types.ModuleType("cflib"),
        "cflib.crtp": types.SimpleNamespace(init_drivers=lambda: None),
        "cflib.crazyflie": types.ModuleType("cflib.crazyflie"),
        "cflib.crazyflie.mem": types.SimpleNamespace(MemoryElement=types.SimpleNamespace(TYPE_TRAJ=0x12), Poly4D=Poly4D),
        "cflib.crazyflie.swarm": types.SimpleNamespace(CachedCfFactory=lambda rw_cache: None, Swarm=Swarm),
    }
    fake["cflib"].crtp = fake["cflib.crtp"]
    saved = {k: sys.modules.get(k) for k in fake}
    sys.modules.update(fake)
    try:
        namespace = {"__name__": "fleet_program"}
        exec(compile(program, "program", "exec"), namespace)
        namespace["time"] = types.SimpleNamespace(time=clock.time, sleep=clock.sleep)
        namespace["main"]()
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    for name, uri in uris.items():
        data = (out / f"fleet.{name}.poly4d").read_bytes()
        pieces = [struct.unpack_from("<33f", data, o) for o in range(0, len(data), 132)]
        written = [c[2] for c in calls if c[0] == "write" and c[1] == uri][0]
        assert [p.duration for p in written] == [p[32] for p in pieces]
        assert [p.z.values for p in written] == [list(p[16:24]) for p in pieces]
        assert ("define", uri, 1, 0, len(pieces)) in calls
        assert [c[3] for c in calls if c[0] == "start" and c[1] == uri] == [False]


def test_broken_manifests_exit_2_naming_the_field(fleet, tmp_path):
    out, _ = fleet
    manifest = json.loads((out / "fleet.fleet.json").read_text())
    bad = with_delays(fleet, tmp_path, {}).parent / "bad.fleet.json"
    manifest["drones"][1]["fly"] = "bezier"
    bad.write_text(json.dumps(manifest))
    p = fly(bad, check=False)
    assert p.returncode == 2 and "drones[1].fly" in p.stderr
    bad.write_text("{}")
    p = fly(bad, check=False)
    assert p.returncode == 2 and "format" in p.stderr
    p = fly(out / "fleet.fleet.json", "--emit", "cflib", "--uri", "cf1=radio://0/80/2M/E7E7E7E701", check=False)
    assert p.returncode == 2 and "cf2" in p.stderr
