"""The module plans what `cfplan solve` plans: on every bundled mission, the same order,
certificate and files, byte for byte (CSV, poly4d, compressed, JSON, and the blobs of a
flight that needs several)."""
import json
import math

import pytest

import cfplan
from conftest import MISSIONS


@pytest.fixture(scope="module", params=MISSIONS, ids=lambda p: p.stem)
def both(request, solved):
    path = str(request.param)
    return cfplan.plan(cfplan.Mission.load(path)), solved(path)


def test_order_and_figures_are_the_cli_s(both):
    plan, cli = both
    assert plan.order == cli.json["order"]
    assert plan.trajectory.n_pieces() == cli.json["pieces"]
    assert plan.trajectory.duration == cli.json["duration_s"]
    assert plan.length_m == cli.json["length_m"]
    assert plan.knots == cli.json["knots"]
    assert plan.handover_stops == cli.json["handover_stops"]
    assert plan.optimiser == cli.json["optimiser"]
    assert plan.time_scale == cli.json["time_scale"]
    assert plan.warnings == cli.json["warnings"]
    assert plan.exported_checks == cli.json["exported_checks"]
    assert plan.feasible is True and cli.json["feasible"] is True
    # Legs (missions/shelf_scan.yaml): the same legs, flown where the CLI says.
    for mine, theirs in zip(plan.legs, cli.json["legs"], strict=True):
        for key in ("id", "kind", "reversed", "start_time_s", "duration_s", "pieces", "time_scale", "deviation_bound_m"):
            assert mine[key] == theirs[key], key
    if cli.json["min_clearance_m"] is None:
        assert plan.certificate.min_clearance_m is None
    else:
        assert plan.certificate.min_clearance_m == cli.json["min_clearance_m"]
        assert plan.certificate.min_clearance_obstacle == cli.json["min_clearance"]["obstacle"]


def test_certificate_checks_are_the_json_s(both):
    plan, cli = both
    ours = [c.to_dict() for c in plan.certificate.checks]
    # The JSON writes non-finite numbers as null.
    for c in ours:
        for k in ("peak", "limit", "attained"):
            if not math.isfinite(c[k]):
                c[k] = None
    assert ours == cli.json["checks"]
    assert [c.name for c in plan.certificate] == [c["name"] for c in cli.json["checks"]]
    assert plan.certificate["velocity"].limit == cli.json["checks"][[c["name"] for c in cli.json["checks"]].index("velocity")]["limit"]


def test_csv_is_byte_identical(both):
    plan, cli = both
    csv = [p for n, p in cli.files.items() if n.endswith(".csv")]
    assert len(csv) == 1
    assert plan.trajectory.to_csv().encode() == csv[0].read_bytes()


def test_json_trajectory_is_byte_identical(both):
    plan, cli = both
    js = [p for n, p in cli.files.items() if n.endswith(".json") and not n.endswith("manifest.json")]
    assert plan.trajectory.to_json().encode() == js[0].read_bytes()


@pytest.mark.parametrize("fmt", ["poly4d", "compressed"])
def test_firmware_tables_are_byte_identical(both, fmt):
    plan, cli = both
    files = sorted((n, p) for n, p in cli.files.items() if n.endswith("." + fmt))
    flight = plan.trajectory_for(fmt)  # the compressed file may hold a faster flight of its own
    mp = flight.memory_plan(fmt)
    assert len(mp.blobs) == len(files)
    if len(files) == 1:
        data = files[0][1].read_bytes()
        assert (flight.poly4d_bytes() if fmt == "poly4d" else flight.compressed_bytes()) == data
        assert mp.blobs[0].bytes == data
        assert mp.blobs[0].offset == 0 and mp.blobs[0].id == 0
    else:
        # NAME-k.fmt, in k order, and the manifest's figures.
        files.sort(key=lambda f: int(f[0].rsplit("-", 1)[1].split(".")[0]))
        manifest = json.loads(next(p for n, p in cli.files.items() if n.endswith(f".{fmt}.manifest.json")).read_text())
        for blob, (_, path), entry in zip(mp.blobs, files, manifest["blobs"]):
            assert blob.bytes == path.read_bytes()
            assert blob.offset == entry["upload_offset"]
            assert blob.id == entry["trajectory_id"]
            assert blob.pieces == entry["pieces"]
            assert blob.start_time_s == entry["start_time_s"]
