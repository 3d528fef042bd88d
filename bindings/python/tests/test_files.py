"""read_c3d, plate loads, read_sto / write_sto against the command line: `exodyn convert` (TRC),
`exodyn inspect --json`, `exodyn grf` and `exodyn compare` on the same files."""

import json

import numpy as np
import pytest

import exodyn
from conftest import without_command_line

WALK1 = "c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d"
PYCGM2 = "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d"


def read_trc(path):
    lines = open(path).read().split("\n")
    labels = [l for l in lines[3].split("\t")[2:] if l]
    rows = [l.split("\t") for l in lines[5:] if l.strip()]
    xyz = np.array([[float(x) if x else np.nan for x in r[2:2 + 3 * len(labels)]] for r in rows])
    return labels, xyz.reshape(len(rows), len(labels), 3)


@pytest.mark.parametrize("rel", [WALK1, PYCGM2])
def test_read_c3d_equals_the_cli(rel, need, cli, tmp_path):
    path = need(rel)
    t = exodyn.read_c3d(path)
    r = cli("convert", path, tmp_path / "m.trc")
    assert r.returncode == 0, r.stderr
    labels, xyz = read_trc(tmp_path / "m.trc")
    assert t.labels == labels
    assert t.markers.shape == (t.n_frames, len(labels), 3)
    np.testing.assert_array_equal(t.markers, xyz)
    r = cli("inspect", path, "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert (t.n_frames, t.rate, t.first_frame, t.point_unit) == (
        info["frames"], info["rate_hz"], info["first_frame"], info["units"])
    assert t.analog_labels == info["analog_channels"]
    assert t.analog_units == info["analog_units"]
    assert t.analog_rate == info["analog_rate_hz"]
    assert [(e["label"], e["context"], e["time"]) for e in t.events] == [
        (e["label"], e["context"], e["time_s"]) for e in info["events"]]
    assert [p["type"] for p in t.plates] == [p["type"] for p in info["force_plates"]]
    assert [[c + 1 for c in p["channels"]] for p in t.plates] == [
        p["channels"] for p in info["force_plates"]]
    assert t.warnings == info["warnings"]
    if t.analogs is not None:
        assert t.analogs.shape[1] == len(t.analog_labels)


def test_plate_loads_equal_exodyn_grf(need, cli, tmp_path):
    path = need(WALK1)
    t = exodyn.read_c3d(path)
    loads = t.plate_loads()
    assert len(loads) == len(t.plates) > 0
    r = cli("grf", path, "-o", tmp_path / "grf.mot")
    assert r.returncode == 0, r.stderr
    g = exodyn.read_sto(tmp_path / "grf.mot")
    for k, l in enumerate(loads, start=1):
        on = ~np.isnan(l["cop"][:, 0])
        assert on.any()
        for name, arr in [("force_v", l["force"]), ("force_p", l["cop"]),
                          ("torque_", l["free_moment"])]:
            for a, axis in enumerate("xyz"):
                col = g[f"plate{k}_{name}{axis}"]
                np.testing.assert_array_equal(col[on], arr[on, a])
                assert (col[~on] == 0).all()


def test_read_c3d_errors_are_the_clis(cli, tmp_path):
    bad = tmp_path / "bad.c3d"
    bad.write_bytes(b"\x02\x50" + b"\x00" * 100)
    with pytest.raises(exodyn.ExodynDataError) as e:
        exodyn.read_c3d(bad)
    r = cli("inspect", bad)
    assert r.returncode == 1
    assert str(bad) in str(e.value)
    assert str(e.value) in r.stderr


def test_sto_round_trip_and_cli_compare(need, cli, tmp_path):
    src = need("opensim-gait2354/OutputReference/subject01_walk1_ik.mot")
    t = exodyn.read_sto(src)
    assert t.in_degrees and "knee_angle_r" in t and len(t) == t.data.shape[0]
    d = t.to_dict()
    np.testing.assert_array_equal(d["knee_angle_r"], t["knee_angle_r"])
    out = tmp_path / "copy.sto"
    exodyn.write_sto(out, t)
    back = exodyn.read_sto(out)
    assert back.columns == t.columns and back.in_degrees
    np.testing.assert_array_equal(back.time, t.time)
    np.testing.assert_array_equal(back.data, t.data)
    r = cli("compare", src, out, "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)
    rows = rows["columns"] if isinstance(rows, dict) else rows
    assert rows and all(c["max_abs_deviation"] == 0 for c in rows)
    with pytest.raises(exodyn.ExodynDataError, match="exists"):
        exodyn.write_sto(out, t)
    exodyn.write_sto(out, time=[0.0, 0.01], data=[[1.0], [2.0]], columns=["x"], force=True)
    assert exodyn.read_sto(out)["x"].tolist() == [1.0, 2.0]
    with pytest.raises(exodyn.ExodynUsageError):
        exodyn.write_sto(out, time=[0.0], data=[[1.0, 2.0]], columns=["x"], force=True)
