"""Reference values for exodyn-signal's smoothing-spline tests.

Run once with the project's peer venv (scipy, opensim 4.6):
    /work/venv/bin/python crates/signal/tests/data/make_spline_reference.py
Writes splines.json next to this script. The tests never run Python.
"""
import json, math, os
import numpy as np
from scipy.interpolate import make_interp_spline, make_smoothing_spline
import scipy
import opensim as osim

here = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(5)
n = 60
x = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0.0, 1.0, n - 2)]))
y = np.sin(2 * np.pi * 1.5 * x) + 0.5 * x ** 2 + 0.05 * rng.standard_normal(n)
te = np.linspace(0.0, 1.0, 37)

out = {"x": x.tolist(), "y": y.tolist(), "t": te.tolist(),
       "made_by": "scipy %s, opensim %s" % (scipy.__version__, osim.GetVersion())}

# Natural quintic interpolation: derivatives 3 and 4 zero at both ends.
bc = ([(3, 0.0), (4, 0.0)], [(3, 0.0), (4, 0.0)])
s5 = make_interp_spline(x, y, k=5, bc_type=bc)
out["quintic_natural"] = [s5(te).tolist(), s5.derivative(1)(te).tolist(), s5.derivative(2)(te).tolist()]

# Cubic smoothing spline, given lambda and GCV (make_smoothing_spline minimises
# sum (y - g)^2 + lam * int g''^2).
lam = 1e-4
c = make_smoothing_spline(x, y, lam=lam)
out["cubic_smoothing_lam"] = lam
out["cubic_smoothing"] = [c(te).tolist(), c.derivative(1)(te).tolist(), c.derivative(2)(te).tolist()]
g = make_smoothing_spline(x, y)
out["cubic_gcv"] = g(te).tolist()
# GCV score V = (RSS/n) / (1 - tr A/n)^2 from the dense hat matrix A (column i = fit of the
# unit vector e_i), independent of any banded trace algorithm.
gcv = []
for lam_i in [1e-7, 1e-6, 1e-5, 3e-5, 1e-4, 1e-3]:
    A = np.column_stack([make_smoothing_spline(x, np.eye(n)[i], lam=lam_i)(x) for i in range(n)])
    r = y - A @ y
    gcv.append([lam_i, float(np.sum(r ** 2) / n / (1 - np.trace(A) / n) ** 2), float(np.trace(A))])
out["cubic_gcv_scores"] = gcv

# OpenSim GCVSpline(5, ...) with default error variance 0 (as GCVSplineSet in the ID tool).
st = osim.Storage()
labels = osim.ArrayStr(); labels.append("time"); labels.append("q")
st.setColumnLabels(labels)
for xi, yi in zip(x, y):
    st.append(float(xi), osim.Vector(1, float(yi)))
spset = osim.GCVSplineSet(5, st)
sp = spset.get(0)
vals, d1, d2 = [], [], []
for t in te:
    arg = osim.Vector(1, float(t))
    vals.append(sp.calcValue(arg))
    d1.append(sp.calcDerivative(osim.StdVectorInt([0]), arg))
    d2.append(sp.calcDerivative(osim.StdVectorInt([0, 0]), arg))
out["opensim_gcvspline5"] = [vals, d1, d2]

with open(os.path.join(here, "splines.json"), "w") as f:
    json.dump(out, f, indent=0)
print("ok")
