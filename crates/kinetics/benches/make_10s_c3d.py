"""Synthesises the 10-second 100 Hz trial with a force plate for the `exodyn analyze` timing in
docs/performance.md "Gait analysis" (the shared data has no 10-s plate trial). Not run by cargo.

    /work/venv/bin/python crates/kinetics/benches/make_10s_c3d.py \
        "/work/shared/data/c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d" \
        /tmp/walk10s.c3d

The pyCGM2 Walking01 trial (493 frames at 100 Hz, 1 plate at 1 kHz) is repeated until 1000
frames: each copy's markers are shifted forward by the pelvis (mean of LASI, RASI) travel of
all copies before it, so the subject keeps walking; the analog channels (plate) are repeated
as they are. At each seam the gait phase jumps (a discontinuity in the markers), so the trial
is a realistic load for timing, not a gait to analyse.
"""
import sys

import ezc3d
import numpy as np

src, dst = sys.argv[1], sys.argv[2]
n_target = 1000
c = ezc3d.c3d(src)
pts = c["data"]["points"]  # 4 x markers x frames
ana = c["data"]["analogs"]  # 1 x channels x samples
labels = c["parameters"]["POINT"]["LABELS"]["value"]
n = pts.shape[2]
ratio = ana.shape[2] // n
pel = [labels.index(l) for l in ("LASI", "RASI")]
pelvis = pts[:3, pel, :].mean(axis=1)
valid = np.where(np.all(np.isfinite(pelvis), axis=0))[0]
travel = pelvis[:, valid[-1]] - pelvis[:, valid[0]]
travel[2] = 0.0  # z up: horizontal travel only
copies, shifts = [], []
k = 0
while sum(p.shape[2] for p in copies) < n_target:
    p = pts.copy()
    p[:3] += (k * travel)[:, None, None]
    copies.append(p)
    k += 1
points = np.concatenate(copies, axis=2)[:, :, :n_target]
analogs = np.concatenate([ana] * k, axis=2)[:, :, : n_target * ratio]
# Keep the source's parameters (force platforms, analog scales); replace the data.
out = c
out["data"]["points"] = points
out["data"]["analogs"] = analogs
if "meta_points" in out["data"]:
    del out["data"]["meta_points"]
out.write(dst)
chk = ezc3d.c3d(dst)
print(f"{dst}: {chk['data']['points'].shape[2]} frames, {chk['data']['points'].shape[1]} markers, "
      f"{chk['data']['analogs'].shape[1]} analog channels x {chk['data']['analogs'].shape[2]} samples, "
      f"{k} copies, travel per copy {np.round(travel, 1)} (file units)")
