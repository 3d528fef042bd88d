"""Reference values from OpenSim 4.6 for exodyn's OpenSim inverse-dynamics tests.

Run once (not by the tests) from the repository root with the peers' venv:
    /work/venv/bin/python crates/kinetics/tests/data/make_opensim_id_reference.py /work/shared/data
Writes crates/kinetics/tests/data/opensim_id_reference.json with
  - "solver": for gait2354 subject01_simbody.osim and gait10dof18musc subject01.osim, random
    (seeded) coordinates q [rad or m], speeds u and accelerations udot, and OpenSim's
    InverseDynamicsSolver generalized forces (gravity, no external loads, all model forces disabled), all keyed by
    coordinate name;
  - "pipeline": what the ID tool does to subject01_walk1_ik.mot before the solver: the times of
    the padded, IIR-filtered, resampled storage and, for three coordinates, the GCV-spline
    (degree 5) value, first and second derivative at the tool's output times;
  - "timing": wall-clock seconds of InverseDynamicsTool.run() on the gait2354 example.
"""
import json, sys, time, os, math, tempfile
import numpy as np
import opensim as osim

osim.Logger.removeFileSink()
osim.Logger.setLevelString("warn")
data = sys.argv[1]
out = {"opensim_version": osim.GetVersionAndDate(), "solver": {}, "pipeline": {}, "timing": {}}

def solver_cases(model_path, n_cases, seed):
    model = osim.Model(model_path)
    s = model.initSystem()
    # muscles off, as the ID tool's <forces_to_exclude> Muscles does: gravity and inertia only
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        fs.get(i).setAppliesForce(s, False)
    coords = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
    names = [c.getName() for c in coords]
    nu = s.getNU()
    # u index of each coordinate: set its speed alone and see which u moves
    uidx = {}
    for c in coords:
        for k in coords:
            k.setSpeedValue(s, 0.0)
        c.setSpeedValue(s, 1.0)
        u = [s.getU().get(i) for i in range(nu)]
        uidx[c.getName()] = int(np.argmax(np.abs(u)))
    rng = np.random.default_rng(seed)
    solver = osim.InverseDynamicsSolver(model)
    cases = []
    for _ in range(n_cases):
        q = {}
        for c in coords:
            lo, hi = c.getRangeMin(), c.getRangeMax()
            if c.getMotionType() == 1:  # rotational
                v = rng.uniform(max(lo, -1.0), min(hi, 1.0))
            else:
                v = rng.uniform(max(lo, -0.5), min(hi, 0.5))
                if c.getName() == "pelvis_ty":
                    v = 0.95 + 0.1 * rng.uniform()
            c.setValue(s, float(v), False)
            q[c.getName()] = float(v)
        model.realizePosition(s)
        u = {n: float(rng.uniform(-2, 2)) for n in names}
        udot = {n: float(rng.uniform(-10, 10)) for n in names}
        for c in coords:
            c.setSpeedValue(s, u[c.getName()])
        model.realizeVelocity(s)
        ud = osim.Vector(nu, 0.0)
        for n in names:
            ud.set(uidx[n], udot[n])
        tau = solver.solve(s, ud)
        cases.append({"q": q, "u": u, "udot": udot,
                      "tau": {n: float(tau.get(uidx[n])) for n in names}})
    return {"model": os.path.relpath(model_path, data), "coordinates": names, "cases": cases}

out["solver"]["gait2354"] = solver_cases(
    os.path.join(data, "opensim-gait2354/OutputReference/subject01_simbody.osim"), 5, 1)
out["solver"]["gait10dof18musc"] = solver_cases(
    os.path.join(data, "opensim-gait10dof18musc/OutputReference/subject01.osim"), 5, 2)

# the ID tool's coordinate processing, stage by stage
ik = os.path.join(data, "opensim-gait2354/OutputReference/subject01_walk1_ik.mot")
st = osim.Storage(ik)
n = st.getSize()
st.pad(n // 2)
st.lowpassIIR(6.0)
times = osim.ArrayDouble()
st.getTimeColumn(times)
tt = [times.get(i) for i in range(times.getSize())]
if st.isInDegrees():
    m = osim.Model(os.path.join(data, "opensim-gait2354/OutputReference/subject01_simbody.osim"))
    m.initSystem()
    m.getSimbodyEngine().convertDegreesToRadians(st)
splines = osim.GCVSplineSet(5, st)
i0 = st.findIndex(0.4)
i1 = st.findIndex(1.6)
tout = tt[i0:i1 + 1]
cols = {}
for name in ["knee_angle_r", "pelvis_ty", "hip_flexion_l"]:
    f = splines.get(name)
    cols[name] = {
        "value": [f.calcValue(osim.Vector(1, t)) for t in tout],
        "d1": [f.calcDerivative(osim.StdVectorInt([0]), osim.Vector(1, t)) for t in tout],
        "d2": [f.calcDerivative(osim.StdVectorInt([0, 0]), osim.Vector(1, t)) for t in tout],
    }
out["pipeline"] = {"coordinates_file": os.path.relpath(ik, data), "padded_size": len(tt),
                   "first_time": tt[0], "last_time": tt[-1], "output_times": tout, "columns": cols}

# the ID tool end to end, timed (the model is loaded once outside the timed loop, as exodyn's
# benchmark also excludes nothing but process start)
setup = os.path.join(data, "opensim-gait2354/subject01_Setup_InverseDynamics.xml")
runs = []
with tempfile.TemporaryDirectory() as tmp:
    for k in range(6):
        t0 = time.perf_counter()
        model = osim.Model(os.path.join(data, "opensim-gait2354/OutputReference/subject01_simbody.osim"))
        tool = osim.InverseDynamicsTool(setup)
        tool.setModel(model)
        tool.setCoordinatesFileName(ik)
        tool.setExternalLoadsFileName(os.path.join(data, "opensim-gait2354/subject01_walk1_grf.xml"))
        tool.setResultsDir(tmp)
        tool.setOutputGenForceFileName("id.sto")
        tool.run()
        runs.append(time.perf_counter() - t0)
    res = osim.Storage(os.path.join(tmp, "id.sto"))
    ref = osim.Storage(os.path.join(data, "opensim-gait2354/OutputReference/ResultsInverseDynamics/inverse_dynamics.sto"))
    labels = res.getColumnLabels()
    maxdiff = 0.0
    for j in range(1, labels.getSize()):
        a = osim.ArrayDouble(); b = osim.ArrayDouble()
        res.getDataColumn(labels.get(j), a); ref.getDataColumn(labels.get(j), b)
        for i in range(a.getSize()):
            maxdiff = max(maxdiff, abs(a.get(i) - b.get(i)))
out["timing"] = {"id_tool_gait2354_seconds": runs[1:], "note": "first run discarded (warm-up); includes model load",
                 "max_abs_diff_vs_reference_sto": maxdiff}
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "opensim_id_reference.json"), "w") as fh:
    json.dump(out, fh, indent=1)
print("done", runs, maxdiff)
