"""cfplan.Trajectory: evaluation against the CSV recomputed with numpy, Crazyswarm2's upload
contract, the formats read back, and the memory plan's layout."""
import io
import math
import struct

import numpy as np
import pytest

import cfplan
from conftest import SOURCE_DIR


def csv_rows(text):
    return np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, usecols=range(33), ndmin=2)


def numpy_eval(rows, t):
    """Position, velocity, acceleration, jerk and yaw at t from CSV rows, with numpy only
    (the piece holding t; at a join the earlier one, as the firmware)."""
    starts = np.concatenate([[0.0], np.cumsum(rows[:, 0])])
    i = int(np.clip(np.searchsorted(starts, t, side="left") - 1, 0, len(rows) - 1))
    tau = t - starts[i]
    out = []
    for axis in range(4):
        c = rows[i, 1 + 8 * axis: 9 + 8 * axis]
        p = np.polynomial.Polynomial(c)
        out.append([p(tau), p.deriv(1)(tau), p.deriv(2)(tau), p.deriv(3)(tau)])
    out = np.array(out)  # axis x derivative
    return out[:3, 0], out[:3, 1], out[:3, 2], out[:3, 3], out[3, 0]


def test_eval_matches_numpy_on_the_csv(figure8_plan):
    traj = figure8_plan.trajectory
    rows = csv_rows(traj.to_csv())
    assert rows.shape == (traj.n_pieces(), 33)
    ts = np.concatenate([np.linspace(0, traj.duration, 237), traj.start_times])
    worst = 0.0
    for t in ts:
        e = traj.eval(t)
        pos, vel, acc, jerk, yaw = numpy_eval(rows, t)
        for ours, theirs in ((e.pos, pos), (e.vel, vel), (e.acc, acc), (e.jerk, jerk)):
            worst = max(worst, float(np.max(np.abs(ours - theirs)) / (1 + np.max(np.abs(theirs)))))
        assert e.yaw == pytest.approx(yaw, abs=1e-12)
    assert worst < 1e-12


def test_sample_is_eval_at_every_time(figure8_plan):
    traj = figure8_plan.trajectory
    ts = np.linspace(-0.5, traj.duration + 0.5, 101)
    s = traj.sample(ts)
    assert set(s) == {"t", "pos", "vel", "acc", "jerk", "snap", "yaw", "yaw_rate", "omega"}
    assert s["pos"].shape == (101, 3) and s["yaw"].shape == (101,)
    for k in (0, 37, 100):
        e = traj.eval(ts[k])
        np.testing.assert_array_equal(s["pos"][k], e.pos)
        np.testing.assert_array_equal(s["acc"][k], e.acc)
        np.testing.assert_array_equal(s["omega"][k], e.omega)
    # Held at both ends with zero derivatives.
    np.testing.assert_array_equal(s["vel"][0], [0, 0, 0])
    np.testing.assert_array_equal(s["pos"][-1], traj.eval(traj.duration + 7.0).pos)
    np.testing.assert_allclose(s["pos"][-1], traj.eval(traj.duration).pos, atol=1e-12)
    np.testing.assert_array_equal(s["vel"][-1], [0, 0, 0])


def test_omega_is_crazyswarm2_s_body_rates(figure8_plan):
    """x and y body rates as uav_trajectory.py computes them from the jerk (z differs: cfplan's
    is the exact body yaw rate)."""
    traj = figure8_plan.trajectory
    for t in np.linspace(0.1, traj.duration - 0.1, 17):
        e = traj.eval(t)
        thrust = e.acc + np.array([0, 0, 9.81])
        z_body = thrust / np.linalg.norm(thrust)
        x_world = np.array([math.cos(e.yaw), math.sin(e.yaw), 0])
        y_body = np.cross(z_body, x_world)
        y_body /= np.linalg.norm(y_body)
        x_body = np.cross(y_body, z_body)
        h_w = (e.jerk - np.dot(e.jerk, z_body) * z_body) / np.linalg.norm(thrust)
        assert e.omega[0] == pytest.approx(-np.dot(h_w, y_body), abs=1e-9)
        assert e.omega[1] == pytest.approx(np.dot(h_w, x_body), abs=1e-9)


def upload_trajectory_reads(trajectory):
    """Exactly what Crazyswarm2's Crazyflie.uploadTrajectory(id, pieceOffset, trajectory) reads:
    trajectory.polynomials[i].duration and .px.p, .py.p, .pz.p, .pyaw.p (as lists)."""
    pieces = []
    for poly in trajectory.polynomials:
        pieces.append((poly.duration, poly.px.p.tolist(), poly.py.p.tolist(), poly.pz.p.tolist(), poly.pyaw.p.tolist()))
    return pieces


def test_crazyswarm2_upload_contract_rebuilds_the_csv_rows(figure8_plan):
    traj = figure8_plan.trajectory
    pieces = upload_trajectory_reads(traj)
    rebuilt = np.array([[d, *x, *y, *z, *yaw] for d, x, y, z, yaw in pieces])
    assert all(len(c) == 8 for p in pieces for c in p[1:])
    # The CSV prints every double in its shortest round-trip form, so the rows are equal bit for bit.
    np.testing.assert_array_equal(rebuilt, csv_rows(traj.to_csv()))
    assert sum(p[0] for p in pieces) == pytest.approx(traj.duration, rel=1e-15)
    # And what Crazyswarm2 would have loaded from the CSV file is the same trajectory.
    assert cfplan.Trajectory.from_rows(rebuilt).to_csv() == traj.to_csv()


def test_csv_round_trip_is_identical(figure8_plan):
    text = figure8_plan.trajectory.to_csv()
    again = cfplan.Trajectory.from_csv(text)
    assert again.to_csv() == text
    assert again.duration == figure8_plan.trajectory.duration


def test_poly4d_bytes_are_the_firmware_layout(figure8_plan):
    traj = figure8_plan.trajectory
    data = traj.poly4d_bytes()
    assert len(data) == 132 * traj.n_pieces()
    for i, poly in enumerate(traj.polynomials):
        values = struct.unpack_from("<33f", data, 132 * i)
        expected = [*poly.px.p, *poly.py.p, *poly.pz.p, *poly.pyaw.p, poly.duration]  # duration last
        np.testing.assert_array_equal(np.float32(values), np.float32(expected))
    decoded = cfplan.Trajectory.from_bytes(data, "poly4d")
    assert decoded.n_pieces() == traj.n_pieces()
    assert np.max(np.abs(decoded.sample(np.linspace(0, traj.duration, 50))["pos"]
                         - traj.sample(np.linspace(0, traj.duration, 50))["pos"])) < 1e-4


def test_compressed_bytes_decode_close_to_the_curve(figure8_plan):
    traj = figure8_plan.trajectory
    decoded = cfplan.Trajectory.from_bytes(traj.compressed_bytes(), "compressed")
    ts = np.linspace(0, traj.duration, 200)
    assert np.max(np.linalg.norm(decoded.sample(ts)["pos"] - traj.sample(ts)["pos"], axis=1)) < 0.003


def test_load_reads_every_format_the_cli_wrote(solved):
    cli = solved(SOURCE_DIR / "missions" / "figure8.yaml")
    ref = cfplan.Trajectory.load(str(cli.files["figure8.csv"]))
    assert ref.format == "csv"
    # The compressed file may hold a flight of its own (solve's compressed_flight).
    own = cli.json.get("compressed_flight")
    for name in ("figure8.json", "figure8.poly4d", "figure8.compressed"):
        t = cfplan.Trajectory.load(str(cli.files[name]))
        assert t.n_pieces() == ref.n_pieces() or name.endswith("compressed")
        expected = own["duration_s"] if own and name.endswith("compressed") else ref.duration
        assert t.duration == pytest.approx(expected, abs=2e-3)
    js = cfplan.Trajectory.load(str(cli.files["figure8.json"]))
    assert js.to_csv() == ref.to_csv()  # full precision
    assert js.mission_name == "figure8"


def test_load_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("duration,x^0\n1,2,3\n")
    with pytest.raises(cfplan.InputError) as e:
        cfplan.Trajectory.load(str(bad))
    assert str(bad) in str(e.value)
    with pytest.raises(cfplan.InputError, match="cannot tell the format from the extension"):
        cfplan.Trajectory.load(str(tmp_path / "x.txt"))


def test_memory_plan_of_a_long_flight_is_double_buffered(solved):
    cli = solved(SOURCE_DIR / "missions" / "inventory.yaml")
    traj = cfplan.Trajectory.load(str(cli.dir / "inventory.json"))
    mp = traj.memory_plan("poly4d")
    assert mp.double_buffered and len(mp) > 1 and mp.type == 0
    assert mp.regions == [(0, 1980), (1980, 1980)]
    assert sum(b.pieces for b in mp.blobs) == traj.n_pieces()
    t = 0.0
    for k, b in enumerate(mp.blobs):
        assert b.id == k % 2 and b.region == k % 2
        assert b.offset == mp.regions[k % 2][0] and b.piece_offset * 132 == b.offset
        assert len(b.bytes) == 132 * b.pieces <= 1980
        assert b.start_time_s == pytest.approx(t, abs=1e-9)
        assert b.trajectory.n_pieces() == b.pieces
        t += b.duration_s
    assert t == pytest.approx(traj.duration, abs=1e-9)
    # The manifest read back is the same flight.
    whole = cfplan.Trajectory.load(str(cli.dir / "inventory.poly4d.manifest.json"))
    assert whole.is_manifest and whole.n_pieces() == traj.n_pieces()


def test_save_writes_what_the_cli_writes(figure8_plan, solved, tmp_path):
    cli = solved(SOURCE_DIR / "missions" / "figure8.yaml")
    paths = figure8_plan.trajectory.save(str(tmp_path / "figure8.poly4d"))
    assert paths == [str(tmp_path / "figure8.poly4d")]
    assert (tmp_path / "figure8.poly4d").read_bytes() == cli.file("figure8.poly4d")


def test_save_warns_about_blobs_that_cannot_be_uploaded_in_time(tmp_path):
    # 40 hovering pieces of 50 ms: blobs of 15 pieces fly 0.75 s, less than the 1 s margin.
    header = "duration," + ",".join(f"{a}^{i}" for a in ("x", "y", "z", "yaw") for i in range(8))
    row = ",".join(["0.05"] + ["1" if c == 16 else "0" for c in range(32)])
    traj = cfplan.Trajectory.from_csv(header + "\n" + "\n".join([row] * 40) + "\n")
    with pytest.warns(UserWarning, match="cannot be uploaded before it starts"):
        paths = traj.save(str(tmp_path / "hover.poly4d"))
    assert len(paths) == 4  # three blobs and the manifest, written all the same


def test_repr_and_docstrings(figure8_plan):
    traj = figure8_plan.trajectory
    assert "pieces" in repr(traj) and "figure8" in repr(traj)
    assert "Blob" in repr(traj.memory_plan().blobs[0])
    for obj in (cfplan.Trajectory, cfplan.Trajectory.eval, cfplan.plan, cfplan.check, cfplan.simulate, cfplan.Mission,
                cfplan.check_fleet, cfplan.Trajectory.memory_plan):
        assert obj.__doc__ and len(obj.__doc__) > 40


def test_an_unwritable_output_is_an_output_error(figure8_plan, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    target = blocker / "figure8.csv"  # inside a regular file: no folder can be made there
    with pytest.raises(cfplan.OutputError) as e:
        figure8_plan.trajectory.save(str(target))
    assert e.value.exit_code == 4 and isinstance(e.value, cfplan.Error)
    assert str(blocker) in str(e.value)
