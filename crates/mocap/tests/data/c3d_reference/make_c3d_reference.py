#!/usr/bin/env python3
"""Reference values for exodyn's C3D reader, from independent readers.

Run once from the repository root with the project's peer venv:
    /work/venv/bin/python crates/mocap/tests/data/c3d_reference/make_c3d_reference.py /work/shared/data
It writes one JSON file per C3D file (named after its path under shared/data) into this
folder. Primary reader: ezc3d (extract_forceplat_data=True). For files ezc3d cannot read
(the SGI/MIPS ones) the pure-Python `c3d` package is used. For every file the `c3d`
package's frame count and labels are recorded too (`c3dpkg`), when it can read the file, so
disagreements between the two readers are visible in the fixture.
Values: markers in file units (NaN written as null), analogs scaled by the readers
(offset, scale, gen_scale), plates in ezc3d's units (N, N·file unit, file unit).
"""
import json, math, os, sys, warnings
import numpy as np

warnings.simplefilter("ignore")
import ezc3d
import c3d as c3dpkg

root = sys.argv[1]
out_dir = os.path.dirname(os.path.abspath(__file__))


def num(x):
    x = float(x)
    return None if not math.isfinite(x) else float("%.7g" % x)


def picks(n):
    return sorted(set([0, n // 2, n - 1])) if n > 0 else []


def continued(group, name):
    vals = []
    if name in group:
        vals += [s.strip() for s in group[name]["value"]]
    k = 2
    while f"{name}{k}" in group:
        vals += [s.strip() for s in group[f"{name}{k}"]["value"]]
        k += 1
    return vals


def from_ezc3d(path):
    e = ezc3d.c3d(path, extract_forceplat_data=True)
    p = e["parameters"]
    pts = e["data"]["points"]
    res = e["data"]["meta_points"]["residuals"]
    an = e["data"]["analogs"]
    nf = pts.shape[2]
    ref = {
        "reader": f"ezc3d {ezc3d.__version__ if hasattr(ezc3d, '__version__') else ''}".strip(),
        "frames": nf,
        "first_frame": e["header"]["points"]["first_frame"] + 1,
        "rate_hz": num(e["header"]["points"]["frame_rate"]),
        "labels": continued(p["POINT"], "LABELS")[: pts.shape[1]],
        "analog_labels": continued(p["ANALOG"], "LABELS")[: an.shape[1]] if "ANALOG" in p else [],
        "analog_rate_hz": num(e["header"]["analogs"]["frame_rate"]),
        "marker_frames": picks(nf),
        "markers": [[[num(v) for v in pts[:3, m, f]] for m in range(pts.shape[1])] for f in picks(nf)],
        "residuals": [[num(res[0, m, f]) for m in range(pts.shape[1])] for f in picks(nf)],
    }
    ns = an.shape[2]
    ref["analog_samples"] = picks(ns)
    ref["analogs"] = [[num(v) for v in an[0, :, s]] for s in picks(ns)]
    plates = []
    for k, pf in enumerate(e["data"].get("platform", [])):
        f = pf["force"]
        if f.shape[1] == 0:
            continue
        fz = np.abs(f[2])
        peak = int(np.nanargmax(fz)) if np.isfinite(fz).any() else 0
        idx = sorted(set([0, f.shape[1] // 2, peak]))
        plates.append({
            "plate": k,
            "units": [pf["unit_force"], pf["unit_moment"], pf["unit_position"]],
            "samples": idx,
            "force": [[num(v) for v in f[:, i]] for i in idx],
            "moment": [[num(v) for v in pf["moment"][:, i]] for i in idx],
            "cop": [[num(v) for v in pf["center_of_pressure"][:, i]] for i in idx],
            "tz": [[num(v) for v in pf["Tz"][:, i]] for i in idx],
        })
    ref["plates"] = plates
    return ref


def from_c3dpkg(path, full, residuals_at=()):
    with open(path, "rb") as fh:
        r = c3dpkg.Reader(fh)
        labels = [s.strip() for s in r.point_labels]
        alabels = [s.strip() for s in r.analog_labels]
        frames = list(r.read_frames())
        ref = {
            "reader": f"c3d {c3dpkg.__version__}",
            "frames": len(frames),
            "first_frame": r.header.first_frame,
            "rate_hz": num(r.point_rate),
            "labels": labels,
            "analog_labels": alabels,
            "analog_rate_hz": num(r.analog_rate),
        }
        # Residuals from the low byte of the 4th word (the c3d package's reading).
        ref["residuals_at"] = [
            [num(frames[i][1][m, 3]) for m in range(frames[i][1].shape[0])] for i in residuals_at
        ]
        if not full:
            return ref
        pk = picks(len(frames))
        ref["marker_frames"] = pk
        mk, rs = [], []
        for i in pk:
            pts = frames[i][1]
            valid = pts[:, 3] >= 0
            mk.append([[num(v) for v in pts[m, :3]] if valid[m] else [None] * 3 for m in range(pts.shape[0])])
            rs.append([num(pts[m, 3]) if valid[m] else -1.0 for m in range(pts.shape[0])])
        ref["markers"], ref["residuals"] = mk, rs
        spf = frames[0][2].shape[1] if len(frames) and frames[0][2].size else 0
        ns = len(frames) * spf
        ref["analog_samples"] = picks(ns) if spf else []
        ref["analogs"] = [[num(v) for v in frames[s // spf][2][:, s % spf]] for s in ref["analog_samples"]]
        ref["plates"] = []
        return ref


DISPUTED = {
    "c3d-org-samples/sample_28/type1.C3D",
    "c3d-org-samples/sample_27/kyowadengyo.c3d",
    "btkdata/Input/C3DSamples/others/Analysis.c3d",
}
files = []
for d, _, names in os.walk(root):
    for n in names:
        if n.lower().endswith(".c3d"):
            files.append(os.path.relpath(os.path.join(d, n), root))
files.sort()
print(len(files), "files")
index = []
for rel in files:
    path = os.path.join(root, rel)
    try:
        ref = from_ezc3d(path)
    except Exception as ex:  # SGI/MIPS: ezc3d refuses
        ref = from_c3dpkg(path, True)
        ref["ezc3d_error"] = str(ex)[:200]
    try:
        # Full values from the second reader where the two disagree (see the README).
        ref["c3dpkg"] = from_c3dpkg(path, rel in DISPUTED, ref.get("marker_frames", ()))
    except Exception as ex:
        ref["c3dpkg"] = {"error": str(ex)[:200]}
    ref["file"] = rel
    name = rel.replace("/", "__").replace(" ", "_") + ".json"
    with open(os.path.join(out_dir, name), "w") as fh:
        json.dump(ref, fh, separators=(",", ":"))
    index.append({"file": rel, "fixture": name, "reader": ref["reader"]})
    print(rel, ref["reader"], ref["frames"])
with open(os.path.join(out_dir, "index.json"), "w") as fh:
    json.dump(index, fh, indent=1)
