"""cfplan.Mission: read by the CLI's reader, built from Python values, and its errors as
Python exceptions with the CLI's messages."""
import numpy as np
import pytest

import cfplan
from conftest import SMALL_MISSION, SOURCE_DIR, cli_error_text

BAD_MISSION = """\
cfplan: 1
name: bad
vehicle: cf99
limits: {velocity: -1, acceleratoin: 2}
start: {position: [0, 0]}
waypoints:
  - {id: a, position: [1, 0, 1]}
  - {id: a, position: [1, 1, 1]}
"""


def test_load_reads_the_bundled_missions():
    m = cfplan.Mission.load(str(SOURCE_DIR / "missions" / "demo.yaml"))
    assert m.name == "demo"
    assert len(m.waypoint_ids) == 20 and m.waypoints.shape == (20, 3)
    assert m.obstacle_ids == ["table-1", "table-2", "shelf", "pillar"]
    np.testing.assert_array_equal(m.start, [0.0, -2.0, 0.3])
    assert m.vehicle["preset"] == "cf21" and m.limits.velocity == 1.0
    assert m.workspace is not None and m.yaml is None
    assert "demo" in repr(m) and "20 waypoints" in repr(m)


def test_from_yaml_keeps_the_text():
    m = cfplan.Mission.from_yaml(SMALL_MISSION)
    assert m.yaml == SMALL_MISSION and m.waypoint_ids == ["a", "b"] and m.formats == ["poly4d", "compressed", "csv"]


def test_errors_are_the_cli_s_messages(tmp_path, cli):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_MISSION)
    code, _, err = cli("solve", path, check=False)
    assert code == 2
    with pytest.raises(cfplan.InputError) as e:
        cfplan.Mission.load(str(path))
    assert cli_error_text(str(e.value)) == err
    assert e.value.exit_code == 2
    assert isinstance(e.value, cfplan.Error) and isinstance(e.value, ValueError)
    keys = {d["key"] for d in e.value.diagnostics}
    assert {"vehicle", "limits.velocity", "limits.acceleratoin", "start.position", "waypoints[1].id"} <= keys
    first = e.value.diagnostics[0]
    assert first["file"] == str(path) and first["line"] >= 1 and first["severity"] == "error"
    # The same text, parsed from a string under the same name, gives the same message.
    with pytest.raises(cfplan.InputError) as again:
        cfplan.Mission.from_yaml(BAD_MISSION, str(path))
    assert str(again.value) == str(e.value)


def test_constructor_from_an_array_plans_like_the_yaml():
    pts = np.array([[0.8, 0.0, 1.0], [0.0, 0.8, 1.2]])
    m = cfplan.Mission(pts, (0, 0, 1.0), name="small", vehicle="cf21",
                       workspace=([-2, -2, 0], [2, 2, 2]), solver={"order": "as_given"},
                       output={"formats": ["poly4d", "compressed", "csv"]})
    assert m.waypoint_ids == ["w1", "w2"]
    np.testing.assert_array_equal(m.waypoints, pts)
    ref = cfplan.Mission.from_yaml(SMALL_MISSION.replace("id: a", "id: w1").replace("id: b", "id: w2"))
    assert cfplan.plan(m).trajectory.to_csv() == cfplan.plan(ref).trajectory.to_csv()


def test_constructor_from_dicts_limits_and_obstacles(tmp_path):
    m = cfplan.Mission(
        [{"id": "shelf-top", "position": [1.0, 1.0, 1.5], "priority": 2, "yaw": 0.5, "hold": 1.0},
         {"id": "door", "position": np.array([-1.0, 1.0, 1.0])}],
        {"position": [0, -1, 0.5], "yaw": 0.0},
        limits=cfplan.Limits(velocity=0.8), finish="last", clearance=0.1,
        workspace={"min": [-2, -2, 0], "max": [2, 2, 2.5]},
        obstacles=[{"id": "crate", "box": {"center": [0, 0.2, 0.5], "size": [0.4, 0.4, 1.0]}},
                   {"id": "ball", "sphere": {"center": [1.5, -1.0, 1.0], "radius": 0.2}},
                   {"id": "pole", "cylinder": {"center": [-1.5, -1.0, 1.0], "radius": 0.1, "height": 2.0}},
                   {"id": "table", "mesh": "meshes/table.stl", "position": [1.6, -1.6, 0.0]},
                   "meshes/crate.stl"],
        base_dir=str(SOURCE_DIR / "missions"))
    assert m.priorities == [2, 1] and m.finish == "last" and m.clearance == 0.1
    assert m.limits.velocity == 0.8 and m.limits.acceleration == 2.0
    assert m.obstacle_ids == ["crate", "ball", "pole", "table", "obstacles[4]"]
    assert "crate" in m.yaml and "door" in m.yaml


def test_constructor_errors_name_the_key():
    with pytest.raises(cfplan.InputError) as e:
        cfplan.Mission([[0, 0, 1], [1, 1]], (0, 0, 1))
    assert "waypoints[1].position" in str(e.value)
    assert "expected a list of 3 numbers" in str(e.value)
    assert e.value.diagnostics[0]["key"] == "waypoints[1].position"
    with pytest.raises(cfplan.InputError, match="limits.velocity"):
        cfplan.Mission([[1, 0, 1]], (0, 0, 1), limits={"velocity": "fast"})
    with pytest.raises(cfplan.InputError, match="unknown vehicle preset 'cf9'"):
        cfplan.Mission([[1, 0, 1]], (0, 0, 1), vehicle="cf9")
    with pytest.raises(cfplan.InputError, match="obstacles\\[0\\]"):
        cfplan.Mission([[1, 0, 1]], (0, 0, 1), obstacles=[{"box": {"center": [0, 0, 0]}}])


def test_warnings_are_kept():
    m = cfplan.Mission([[1, 0, 1]], {"position": [0, 0, 1], "yaw": 90})
    assert any("radians are expected" in w["message"] for w in m.warnings)


def test_strings_that_look_like_yaml_values_stay_strings():
    m = cfplan.Mission([{"id": "yes", "position": [1, 0, 1]}, {"id": "1", "position": [0, 1, 1]}], (0, 0, 1),
                       name='quote " and: colon')
    assert m.waypoint_ids == ["yes", "1"] and m.name == 'quote " and: colon'
