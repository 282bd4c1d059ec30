"""cfplan.plan(): the GIL is released while it plans, progress reaches Python, and failures
are Python exceptions with the CLI's messages."""
import threading
import time

import pytest

import cfplan
from conftest import SMALL_MISSION, SOURCE_DIR, cli_error_text

# A waypoint shut in a closed box: no route reaches it.
CAGED = """\
cfplan: 1
name: caged
vehicle: cf21
workspace: {min: [-3, -3, 0], max: [3, 3, 3]}
start: {position: [-2, -2, 1.0]}
waypoints:
  - {id: inside, position: [1, 1, 1.5]}
obstacles:
  - {id: floor,   box: {center: [1, 1, 0.45], size: [1.2, 1.2, 0.1]}}
  - {id: ceiling, box: {center: [1, 1, 2.55], size: [1.2, 1.2, 0.1]}}
  - {id: west,    box: {center: [0.45, 1, 1.5], size: [0.1, 1.2, 2.2]}}
  - {id: east,    box: {center: [1.55, 1, 1.5], size: [0.1, 1.2, 2.2]}}
  - {id: south,   box: {center: [1, 0.45, 1.5], size: [1.2, 0.1, 2.2]}}
  - {id: north,   box: {center: [1, 1.55, 1.5], size: [1.2, 0.1, 2.2]}}
"""

IN_OBSTACLE = SMALL_MISSION.replace("output:", "obstacles:\n  - {id: crate, box: {center: [0.8, 0, 1.0], size: [0.4, 0.4, 0.4]}}\noutput:")


def test_plan_result(small_mission):
    p = cfplan.plan(small_mission)
    assert p.order == ["a", "b"] and p.feasible and p.certificate.status == "feasible"
    assert p.trajectory.n_pieces() >= 3 and p.trajectory.duration > 0
    assert set(p.times) == {"routes", "order", "trajectory", "verify", "total"}
    assert p.times["total"] >= p.times["trajectory"] > 0
    assert p.route.shape[1] == 3 and p.seed == 1
    assert {c["format"] for c in p.exported_checks} == {"poly4d", "compressed"}
    names = [c.name for c in p.certificate.checks]
    assert {"velocity", "acceleration", "tilt", "yaw_rate"} <= set(names)
    for c in p.certificate.checks:
        assert c.verdict == "satisfied" and c.ok
        assert (c.peak >= c.attained - 1e-9) if not c.lower_bound else (c.peak <= c.attained + 1e-9)
    assert "feasible" in repr(p) and "velocity" in repr(p.certificate["velocity"])


def test_seed_is_the_cli_s(small_mission):
    assert cfplan.plan(small_mission, seed=7).seed == 7
    # The order is as given, so any seed gives the same flight here.
    assert cfplan.plan(small_mission, seed=7).trajectory.to_csv() == cfplan.plan(small_mission).trajectory.to_csv()


def test_flown_tables_are_certified(small_mission):
    p = cfplan.plan(small_mission)
    for fmt in ("poly4d", "compressed"):
        flown = p.flown(fmt)
        assert cfplan.check(flown, mission=small_mission).status == "feasible"


def test_progress_is_called_with_status_lines(small_mission):
    lines = []
    cfplan.plan(small_mission, progress=lines.append)
    assert lines and all(isinstance(s, str) and s for s in lines)


def test_progress_exception_reaches_the_caller(small_mission):
    def boom(_):
        raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        cfplan.plan(small_mission, progress=boom)


def test_the_gil_is_released_while_planning():
    """The main thread keeps running Python while plan() works in another thread. Were the GIL
    held, the main thread could only take a step when the planner runs Python itself (at a
    progress line: at most a step or two each), so between the first and the last progress
    line it would count no more than a few per line; it counts far more. No timing in the
    verdict: the sleep only hands the GIL over."""
    mission = cfplan.Mission.load(str(SOURCE_DIR / "missions" / "demo.yaml"))
    ticks = [0]
    seen = []  # the main thread's tick count at each progress line

    result = {}
    planner = threading.Thread(target=lambda: result.setdefault(
        "plan", cfplan.plan(mission, progress=lambda _: seen.append(ticks[0]))))
    planner.start()
    while planner.is_alive():
        ticks[0] += 1
        time.sleep(0.0002)
    planner.join()
    assert result["plan"].feasible
    assert len(seen) >= 2
    between = seen[-1] - seen[0]
    assert between > 3 * len(seen) + 20, (
        f"the main thread took {between} steps during {len(seen)} progress lines: the GIL was held while planning")


def test_a_point_in_an_obstacle_is_an_input_error(tmp_path, cli):
    path = tmp_path / "in_obstacle.yaml"
    path.write_text(IN_OBSTACLE)
    code, _, err = cli("solve", path, "-o", tmp_path / "out", check=False)
    assert code == 2
    with pytest.raises(cfplan.InputError) as e:
        cfplan.plan(cfplan.Mission.load(str(path)))
    assert cli_error_text(str(e.value)) == err
    assert "crate" in str(e.value)


def test_an_unreachable_point_is_a_planning_error(tmp_path, cli):
    path = tmp_path / "caged.yaml"
    path.write_text(CAGED)
    code, _, err = cli("solve", path, "-o", tmp_path / "out", check=False)
    assert code == 3
    with pytest.raises(cfplan.PlanningError) as e:
        cfplan.plan(cfplan.Mission.load(str(path)))
    assert e.value.exit_code == 3 and isinstance(e.value, cfplan.Error) and not isinstance(e.value, ValueError)
    assert cli_error_text(str(e.value)) == err
    assert "no collision-free route reaches waypoint 'inside'" in str(e.value)


def test_plans_in_parallel_threads_are_the_serial_ones():
    """With the GIL released, two threads plan at once: each gets what it gets alone."""
    missions = [cfplan.Mission.load(str(SOURCE_DIR / "missions" / f"{n}.yaml")) for n in ("window", "photo_tour")]
    serial = [cfplan.plan(m).trajectory.to_csv() for m in missions]
    parallel = [[], []]

    def run(i):
        for _ in range(3):
            parallel[i].append(cfplan.plan(missions[i]).trajectory.to_csv())

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == [[serial[0]] * 3, [serial[1]] * 3]
