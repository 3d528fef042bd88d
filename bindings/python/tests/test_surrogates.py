"""ANFIS, response surfaces and linkages against `exodyn anfis train|predict`, `exodyn rsm fit`
and `exodyn linkage solve` on the same data: the same model files (provenance aside: the
CLI's records its command line) and the same numbers."""

import csv
import json

import numpy as np
import pytest

import exodyn


def write_csv(path, names, cols):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*cols):
            w.writerow([repr(float(x)) for x in row])


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def pendulum(n=200):
    t = np.arange(n) / n
    th = np.sin(2 * np.pi * t)
    om = 2 * np.pi * np.cos(2 * np.pi * t)
    return th, om, 0.5 * om + 2.943 * np.sin(th)


def without_provenance(text):
    d = json.loads(text)
    d.pop("provenance", None)
    return d


@pytest.mark.parametrize("structure", [["--mfs", "2"], ["--cluster-radius", "0.5"]])
def test_anfis_equals_the_cli(structure, cli, tmp_path):
    th, om, tq = pendulum()
    write_csv(tmp_path / "d.csv", ["angle", "velocity", "torque"], [th, om, tq])
    r = cli("anfis", "train", "--data", tmp_path / "d.csv", "--inputs", "angle,velocity",
            "--output", "torque", *structure, "--epochs", "20", "--seed", "0",
            "-o", tmp_path / "m.json")
    assert r.returncode == 0, r.stderr
    kw = dict(mfs=[2]) if structure[0] == "--mfs" else dict(cluster_radius=0.5)
    m = exodyn.anfis_fit(np.c_[th, om], tq, ["angle", "velocity"], "torque", epochs=20, seed=0,
                         **kw)
    assert without_provenance(m.to_json()) == without_provenance((tmp_path / "m.json").read_text())
    assert m.inputs == ["angle", "velocity"] and m.output == "torque" and m.n_rules > 0
    r = cli("anfis", "predict", "--model", tmp_path / "m.json", "--data", tmp_path / "d.csv",
            "-o", tmp_path / "p.csv")
    assert r.returncode == 0, r.stderr
    head, p = read_csv(tmp_path / "p.csv")
    np.testing.assert_array_equal(m.predict(np.c_[th, om]), p[:, head.index("torque")])
    back = exodyn.Anfis.from_json((tmp_path / "m.json").read_text())
    np.testing.assert_array_equal(back.predict(np.c_[th, om]), m.predict(np.c_[th, om]))
    assert m.train_rmse < 0.2 * np.std(tq)


def test_anfis_errors():
    th, om, tq = pendulum(20)
    with pytest.raises(exodyn.ExodynUsageError, match="also an input"):
        exodyn.anfis_fit(np.c_[th, om], tq, ["angle", "torque"], "torque")
    with pytest.raises(exodyn.ExodynUsageError):
        exodyn.anfis_fit(np.c_[th, om], tq, ["angle", "velocity"], "torque", mf="triangle")


def test_rsm_equals_the_cli(cli, tmp_path):
    rng = np.random.default_rng(1)
    x1, x2 = rng.uniform(-1, 1, 30), rng.uniform(0, 2, 30)
    y = 1.0 + 2.0 * x1 - 0.5 * x2 + 0.75 * x1 * x2 + 0.3 * x1**2 - 0.2 * x2**2
    write_csv(tmp_path / "d.csv", ["x1", "x2", "y"], [x1, x2, y])
    r = cli("rsm", "fit", "--data", tmp_path / "d.csv", "--inputs", "x1,x2", "--outputs", "y",
            "-o", tmp_path / "s.json")
    assert r.returncode == 0, r.stderr
    s = exodyn.rsm_fit(tmp_path / "d.csv", ["x1", "x2"], ["y"])
    assert without_provenance(s.to_json()) == without_provenance((tmp_path / "s.json").read_text())
    assert s.kinds == ["polynomial"] and s.outputs == ["y"]
    # A full quadratic fitted to an exact quadratic reproduces it (independent of the CLI).
    np.testing.assert_allclose(s.predict(np.c_[x1, x2])[:, 0], y, atol=1e-9)
    with pytest.raises(exodyn.ExodynUsageError) as e:
        exodyn.rsm_fit(tmp_path / "d.csv", ["x1", "x2"], ["y"], model="cubic")
    r = cli("rsm", "fit", "--data", tmp_path / "d.csv", "--inputs", "x1,x2", "--outputs", "y",
            "--model", "cubic", "-o", tmp_path / "t.json")
    assert r.returncode == 2 and r.stderr.strip() == "error: " + str(e.value)


@pytest.mark.parametrize("preset", ["four-bar", "seed003-leg"])
def test_linkage_solve_equals_the_cli(preset, cli, tmp_path):
    r = cli("linkage", "solve", "--preset", preset, "--steps", "36", "--derivatives",
            "-o", tmp_path / "l.csv")
    assert r.returncode == 0, r.stderr
    head, want = read_csv(tmp_path / "l.csv")
    s = exodyn.linkage_solve(preset=preset, steps=36, derivatives=True)
    col = {h: want[:, k] for k, h in enumerate(head)}
    np.testing.assert_array_equal(s["crank_angle"], col["crank_angle"])
    np.testing.assert_array_equal(s["time"], col["time"])
    for name, xy in s["points"].items():
        np.testing.assert_array_equal(xy[:, 0], col[f"{name}_x"])
        np.testing.assert_array_equal(xy[:, 1], col[f"{name}_y"])
        np.testing.assert_array_equal(s["velocities"][name][:, 0], col[f"{name}_vx"])
        np.testing.assert_array_equal(s["accelerations"][name][:, 1], col[f"{name}_ay"])
    for name, a in s["angles"].items():
        np.testing.assert_array_equal(a, col[name])
    for name, a in s["angle_rates"].items():
        np.testing.assert_array_equal(a, col[name])
    with pytest.raises(exodyn.ExodynUsageError) as e:
        exodyn.linkage_solve(preset="nope")
    r = cli("linkage", "solve", "--preset", "nope", "-o", tmp_path / "x.csv")
    assert r.returncode == 2 and r.stderr.strip() == "error: " + str(e.value)
