"""Reference values for exodyn-signal's filter tests.

Run once with the project's peer venv (scipy 1.x, opensim 4.6):
    /work/venv/bin/python crates/signal/tests/data/make_reference.py
It writes scipy_filters.json and opensim_iir.json next to this script. The tests never run Python.
"""
import json, math, os, sys
import numpy as np
from scipy import signal

here = os.path.dirname(os.path.abspath(__file__))
fs = 100.0
n = 200
rng = np.random.default_rng(3)
t = np.arange(n) / fs
x = (np.sin(2 * np.pi * 1.3 * t) + 0.4 * np.sin(2 * np.pi * 9.0 * t + 0.3)
     + 0.2 * np.cos(2 * np.pi * 23.0 * t) + 0.05 * rng.standard_normal(n) + 0.7 * t)

def corrected(fc, order, band):
    # Winter's double-pass correction applied to the prewarped cut-off:
    # K = tan(pi fc/fs) / C (low-pass) or * C (high-pass), C = (2^(1/2) - 1)^(1/(2 order)).
    c = (2 ** 0.5 - 1) ** (1 / (2 * order))
    k = math.tan(math.pi * fc / fs)
    k = k / c if band == "low" else k * c
    return fs / math.pi * math.atan(k)

cases = []
def add(name, order, fdesign, band):
    sos = signal.butter(order, fdesign, btype=band, fs=fs, output="sos")
    y = signal.sosfiltfilt(sos, x)
    cases.append({"name": name, "order": order, "design_hz": fdesign, "band": band,
                  "sos": sos.tolist(), "y": y.tolist()})

add("zero_lag_lowpass_4th_6hz", 2, corrected(6.0, 2, "low"), "low")
add("zero_lag_lowpass_8th_10hz", 4, corrected(10.0, 4, "low"), "low")
add("zero_lag_highpass_4th_2hz", 2, corrected(2.0, 2, "high"), "high")
add("uncorrected_lowpass_order3_10hz", 3, 10.0, "low")
add("uncorrected_highpass_order5_4hz", 5, 4.0, "high")

with open(os.path.join(here, "scipy_filters.json"), "w") as f:
    json.dump({"rate_hz": fs, "x": x.tolist(), "cases": cases,
               "made_by": "scipy %s butter(..., output='sos') + sosfiltfilt (default padtype odd, padlen)" % __import__("scipy").__version__},
              f, indent=0)

# OpenSim: Storage.pad(n/2) then Storage.lowpassIIR(6 Hz), as the ID tool does.
import opensim as osim
mot = sys.argv[1] if len(sys.argv) > 1 else "/work/shared/data/opensim-gait2354/subject01_walk1_ik.mot"
st = osim.Storage(mot)
col = "knee_angle_r"
raw = osim.ArrayDouble()
st.getDataColumn(col, raw)
raw = [raw.get(i) for i in range(raw.getSize())]
tt = osim.ArrayDouble(); st.getTimeColumn(tt)
times = [tt.get(i) for i in range(tt.getSize())]
st.pad(st.getSize() // 2)
st.lowpassIIR(6.0)
out = osim.ArrayDouble(); st.getDataColumn(col, out, -1e6)  # startTime defaults to 0: include the padding
ptimes = osim.ArrayDouble(); st.getTimeColumn(ptimes)
with open(os.path.join(here, "opensim_iir.json"), "w") as f:
    json.dump({"column": col, "source": "opensim-gait2354/subject01_walk1_ik.mot", "times": times,
               "x": raw, "cutoff_hz": 6.0,
               "padded_times": [ptimes.get(i) for i in range(ptimes.getSize())],
               "padded_filtered": [out.get(i) for i in range(out.getSize())],
               "made_by": "opensim %s Storage.pad(n//2); Storage.lowpassIIR(6.0)" % osim.GetVersion()}, f, indent=0)
print("ok")

# Second case: exactly uniform times (dt = 1/64 s is exact in binary), so OpenSim does NOT
# resample before filtering (Storage::lowpassIIR resamples with a quintic GCV spline whenever
# avgDt - minDt > 1e-16, which happens for the rounded times of real files such as the one above).
dt = 1.0 / 64.0
nu = 90
tu = [i * dt for i in range(nu)]
xu = [math.sin(2 * math.pi * 1.1 * t) + 0.3 * math.cos(2 * math.pi * 7.0 * t) + 0.5 * t for t in tu]
su = osim.Storage()
labels = osim.ArrayStr(); labels.append("time"); labels.append("q")
su.setColumnLabels(labels)
for t, v in zip(tu, xu):
    vec = osim.Vector(1, v)
    su.append(t, vec)
su.pad(su.getSize() // 2)
su.lowpassIIR(6.0)
ou = osim.ArrayDouble(); su.getDataColumn("q", ou, -1e6)
with open(os.path.join(here, "opensim_iir_uniform.json"), "w") as f:
    json.dump({"dt": dt, "x": xu, "cutoff_hz": 6.0,
               "padded_filtered": [ou.get(i) for i in range(ou.getSize())],
               "made_by": "opensim %s Storage (uniform t = i/64 s); pad(n//2); lowpassIIR(6.0)" % osim.GetVersion()}, f, indent=0)

# Third case: the ID tool's coordinate kinematics. After pad + lowpassIIR (above, `st`), OpenSim
# splines the padded storage with GCVSplineSet(5, ·) and evaluates q, q̇, q̈ at the storage's
# own times from the last one at or before 0.4 s to the last one at or before 1.6 s (the ID
# time range of subject01_walk1).
st = osim.Storage(mot)
st.pad(st.getSize() // 2)
st.lowpassIIR(6.0)
splines = osim.GCVSplineSet(5, st)
sp = splines.get(col)
tt = osim.ArrayDouble(); st.getTimeColumn(tt)
grid = [tt.get(i) for i in range(tt.getSize())]
# as Storage::findIndex: the last sample at or before each end of the range
i0 = max(i for i, t in enumerate(grid) if t <= 0.4)
i1 = max(i for i, t in enumerate(grid) if t <= 1.6)
sel = grid[i0:i1 + 1]
q, qd, qdd = [], [], []
for t in sel:
    a = osim.Vector(1, t)
    q.append(sp.calcValue(a))
    qd.append(sp.calcDerivative(osim.StdVectorInt([0]), a))
    qdd.append(sp.calcDerivative(osim.StdVectorInt([0, 0]), a))
with open(os.path.join(here, "opensim_id_kinematics.json"), "w") as f:
    json.dump({"column": col, "source": "opensim-gait2354/subject01_walk1_ik.mot", "cutoff_hz": 6.0,
               "t_start": 0.4, "t_end": 1.6, "times": sel, "q": q, "qd": qd, "qdd": qdd,
               "made_by": "opensim %s Storage.pad(n//2); lowpassIIR(6); GCVSplineSet(5); calcValue/calcDerivative" % osim.GetVersion()},
              f, indent=0)
