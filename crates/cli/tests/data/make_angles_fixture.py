"""Reference Cardan/Euler angles for `exodyn angles` (tests/angles.rs), made outside the
repository with numpy, scipy and ezc3d:

    python3 -m venv venv && venv/bin/pip install numpy scipy ezc3d
    venv/bin/python make_angles_fixture.py ../shared/data/btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d > angles_pig_scipy.csv

Frames are built here independently of exodyn from the raw marker coordinates (no gap filling,
no filtering), with the same definitions as exodyn's `pig` preset; the relative rotations are
decomposed by scipy's Rotation.as_euler with intrinsic (upper-case) sequences, R = R_a R_b R_c.
Every 10th frame where all markers are present; angles in rad."""
import sys
import numpy as np
import ezc3d
from scipy.spatial.transform import Rotation

c = ezc3d.c3d(sys.argv[1])
labels = c["parameters"]["POINT"]["LABELS"]["value"]
pts = c["data"]["points"][:3]  # 3 x markers x frames, mm
first = c["header"]["points"]["first_frame"]  # 0-based in ezc3d
rate = c["header"]["points"]["frame_rate"]

def m(name):
    p = pts[:, labels.index(name), :].T.astype(float)
    p[np.all(p == 0.0, axis=1)] = np.nan
    return p

def mean(*names):
    return sum(m(n) for n in names) / len(names)

AX = {"x": 0, "y": 1, "z": 2}

def frame(o, a, p, primary, secondary):
    neg1, pa = primary.startswith("-"), AX[primary[-1]]
    neg2, sa = secondary.startswith("-"), AX[secondary[-1]]
    e1 = a - o
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    v = p - o
    w = v - e1 * np.sum(e1 * v, axis=1)[:, None]
    e2 = w / np.linalg.norm(w, axis=1)[:, None]
    if neg1: e1 = -e1
    if neg2: e2 = -e2
    third = 3 - pa - sa
    e3 = np.cross(e1, e2) if (sa - pa) % 3 == 1 else np.cross(e2, e1)
    r = np.zeros((len(o), 3, 3))
    r[:, :, pa] = e1
    r[:, :, sa] = e2
    r[:, :, third] = e3
    return r

pelvis = frame(mean("LASI", "RASI"), m("LASI"), mean("LPSI", "RPSI"), "y", "-x")
thigh_r = frame(m("RKNE"), m("RASI"), m("RTHI"), "z", "-y")
shank_l = frame(m("LANK"), m("LKNE"), m("LTIB"), "z", "y")
foot_l = frame(m("LHEE"), m("LTOE"), m("LANK"), "x", "z")
# progression: horizontal displacement of the pelvis origin, first to last finite frame; z up
o = mean("LASI", "RASI")
ok = np.where(np.all(np.isfinite(o), axis=1))[0]
d = o[ok[-1]] - o[ok[0]]
x = np.array([d[0], d[1], 0.0]); x /= np.linalg.norm(x)
z = np.array([0.0, 0.0, 1.0]); y = np.cross(z, x)
prog = np.column_stack([x, y, z])

pairs = {
    "pelvis": (np.broadcast_to(prog, pelvis.shape), pelvis),
    "hip_r": (pelvis, thigh_r),
    "ankle_l": (shank_l, foot_l),
}
seqs = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"]
print("frame,time,angle,sequence,a1,a2,a3")
n = pts.shape[2]
for f in range(0, n, 10):
    for name, (ref, seg) in pairs.items():
        if not (np.all(np.isfinite(ref[f])) and np.all(np.isfinite(seg[f]))):
            continue
        rel = ref[f].T @ seg[f]
        for s in seqs:
            a = Rotation.from_matrix(rel).as_euler(s)
            print(f"{f},{float((f + first) / rate)!r},{name},{s},{float(a[0])!r},{float(a[1])!r},{float(a[2])!r}")
