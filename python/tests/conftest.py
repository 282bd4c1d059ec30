"""Shared fixtures: the module, the cfplan binary the module must agree with, the bundled
missions and the CLI's outputs for them (solved once per session)."""
import json
import os
import pathlib
import subprocess

import pytest

import cfplan  # PYTHONPATH=build/python (ctest sets it)

SOURCE_DIR = pathlib.Path(os.environ.get("CFPLAN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("CFPLAN_BINARY", SOURCE_DIR / "build" / "cfplan"))
# Single-drone missions (the module plans those; fleet missions are solved by the CLI).
MISSIONS = sorted(m for m in (SOURCE_DIR / "missions").glob("*.yaml") if "\nfleet:" not in m.read_text())
FLEET_MISSIONS = sorted(m for m in (SOURCE_DIR / "missions").glob("*.yaml") if "\nfleet:" in m.read_text())

# A small mission for the loops (a few tenths of a second per plan).
SMALL_MISSION = """\
cfplan: 1
name: small
vehicle: cf21
workspace: {min: [-2, -2, 0], max: [2, 2, 2]}
start: {position: [0, 0, 1.0]}
finish: start
waypoints:
  - {id: a, position: [0.8, 0.0, 1.0]}
  - {id: b, position: [0.0, 0.8, 1.2]}
solver: {order: as_given}
output: {formats: [poly4d, compressed, csv]}
"""


def run_cli(*args, check=True):
    """Runs the cfplan binary; returns (exit code, stdout, stderr)."""
    p = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"cfplan {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="session")
def cli():
    assert CLI.exists(), f"{CLI}: the cfplan binary is needed to compare with (build the cfplan target)"
    return run_cli


class Solved:
    """`cfplan --json solve MISSION -o DIR --no-report`: its JSON and its files."""

    def __init__(self, mission, directory):
        _, out, _ = run_cli("--json", "solve", mission, "-o", directory, "--no-report")
        self.json = json.loads(out)
        self.dir = pathlib.Path(directory)
        self.files = {pathlib.Path(o["path"]).name: pathlib.Path(o["path"]) for o in self.json["outputs"]}

    def file(self, name):
        return self.files[name].read_bytes()


@pytest.fixture(scope="session")
def solved(tmp_path_factory):
    """solved(mission_path) -> Solved, each mission solved by the CLI once per session."""
    cache = {}

    def get(mission):
        key = str(mission)
        if key not in cache:
            cache[key] = Solved(mission, tmp_path_factory.mktemp(pathlib.Path(mission).stem))
        return cache[key]

    return get


@pytest.fixture(scope="session")
def small_mission():
    return cfplan.Mission.from_yaml(SMALL_MISSION)


@pytest.fixture(scope="session")
def figure8_plan():
    return cfplan.plan(cfplan.Mission.load(str(SOURCE_DIR / "missions" / "figure8.yaml")))
