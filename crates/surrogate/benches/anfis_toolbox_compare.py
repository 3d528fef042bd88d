"""Peer comparison for exodyn's ANFIS: anfis-toolbox 0.2.2 (PyPI) on the same data, same MFs, same
epochs. Run once; the figures go to docs/performance.md and docs/validation.md ("ANFIS") and the
error figures to crates/surrogate/tests/data/anfis_toolbox_winter.json (a fixture the Rust test
compares against). The product and the tests never run Python.

    cargo run -p exodyn-surrogate --example winter_gait_csv -- ../shared/data/winter/csv /tmp/winter_gait.csv
    /work/venv/bin/python crates/surrogate/benches/anfis_toolbox_compare.py /tmp/winter_gait.csv \
        > crates/surrogate/tests/data/anfis_toolbox_winter.json

Settings (identical on the exodyn side, tests/anfis_gait.rs and benches/anfis.rs):
- gait: Winter stride (106 frames) per joint, inputs angle [rad], velocity [rad/s],
  acceleration [rad/s^2], output moment [N m]; training = odd frames (1, 3, ..., 105),
  checking = even frames (2, 4, ..., 106); grid partition, 2 generalised-bell MFs per input
  (8 rules), range padded by 10 %, overlap 0.5 (a = spacing * 1.5 / 2, b = 2); hybrid learning
  (least squares + gradient descent on the premises), 100 epochs, learning rate 0.01.
- speed: 1272 samples filling the box theta in [-1, 1] rad, omega in [-10, 10] rad/s,
  alpha in [-100, 100] rad/s^2 (R3 low-discrepancy sequence, box_samples in benches/anfis.rs),
  torque = 0.3 alpha + 2.943 sin(theta) + 0.5 omega + 0.05 omega |omega|; 3 bell MFs per
  input (27 rules); seconds per hybrid epoch (10-epoch fits, median of 3).

anfis-toolbox's HybridTrainer never resets its premise gradients (they accumulate across
epochs), so its parameters differ from a textbook per-epoch implementation: compare errors.
"""
import json
import math
import sys
import time

import numpy as np
import anfis_toolbox
from anfis_toolbox import ANFISRegressor


def rmse(a, b):
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


def regressor(n_mfs, epochs):
    return ANFISRegressor(n_mfs=n_mfs, mf_type="bell", init="grid", overlap=0.5, margin=0.10,
                          optimizer="hybrid", epochs=epochs, learning_rate=0.01, random_state=0,
                          verbose=False)


def gait(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    odd = data["frame"] % 2 == 1
    out = {}
    for joint in ["ankle", "knee", "hip"]:
        cols = [f"{joint}_angle", f"{joint}_velocity", f"{joint}_acceleration"]
        X = np.column_stack([data[c] for c in cols])
        y = data[f"{joint}_moment"]
        Xt, yt, Xc, yc = X[odd], y[odd], X[~odd], y[~odd]
        reg = regressor(2, 100)
        t0 = time.perf_counter()
        reg.fit(Xt, yt, validation_data=(Xc, yc))
        seconds = time.perf_counter() - t0
        val = [v for v in reg.training_history_.get("val", []) if v is not None]
        out[joint] = {
            "train_rmse": rmse(reg.predict(Xt), yt),
            "check_rmse": rmse(reg.predict(Xc), yc),
            "best_check_rmse": math.sqrt(min(val)) if val else None,
            "train_seconds_100_epochs": seconds,
        }
    return out


def box_samples(n):
    """Same as box_samples in benches/anfis.rs (R3 low-discrepancy sequence)."""
    i = np.arange(n, dtype=float)
    fr = lambda a: np.modf(0.5 + i * a)[0]
    th = -1.0 + 2.0 * fr(0.8191725133961645)
    om = -10.0 + 20.0 * fr(0.6710436067037893)
    al = -100.0 + 200.0 * fr(0.5497004779019703)
    return np.column_stack([th, om, al]), 0.3 * al + 2.943 * np.sin(th) + 0.5 * om + 0.05 * om * np.abs(om)


def speed():
    X, y = box_samples(1272)
    epochs = 10
    times = []
    for _ in range(3):
        reg = regressor(3, epochs)
        t0 = time.perf_counter()
        reg.fit(X, y)
        times.append((time.perf_counter() - t0) / epochs)
    return {"samples": 1272, "rules": 27, "epochs_per_run": epochs,
            "seconds_per_epoch_runs": times, "seconds_per_epoch_median": float(np.median(times)),
            "train_rmse_after_10_epochs": rmse(reg.predict(X), y)}


if __name__ == "__main__":
    result = {
        "tool": f"anfis-toolbox {getattr(anfis_toolbox, '__version__', '0.2.2')}",
        "numpy": np.__version__,
        "python": sys.version.split()[0],
        "gait": gait(sys.argv[1]),
        "speed": speed(),
    }
    print(json.dumps(result, indent=2))
