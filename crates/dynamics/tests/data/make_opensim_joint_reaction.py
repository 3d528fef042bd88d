"""Joint reactions of OpenSim 4.6's JointReaction analysis on gait2354, for tests/joint_reactions.rs.

Run once (never by the tests), from a scratch virtualenv with `pip install opensim==4.6`:
    python make_opensim_joint_reaction.py /work/shared/data > opensim_joint_reaction.json
Model: opensim-gait2354/OutputReference/subject01_simbody.osim with its force set removed (no
muscles; gravity and inertia only) and one CoordinateActuator (optimal force 1) per coordinate.
Per case, seeded random coordinates q, speeds u, accelerations udot (as make_opensim_id_reference.py
in crates/kinetics draws them); tau = InverseDynamicsSolver(q, u, udot) is applied through the
actuators' override actuation, so the JointReaction analysis (which realizes accelerations by
forward dynamics) sees exactly udot (udot_check records what it saw). The analysis is run three
times: on the child, expressed in ground; on the child, expressed in the child body; on the parent,
expressed in the parent body. Each reaction is (fx fy fz mx my mz), the moment about the point
JointReaction reports (the joint's child frame origin for on-child, its parent frame origin for
on-parent); the point (px py pz) in the express frame is stored too.
"""
import json, os, sys, tempfile
import numpy as np
import opensim as osim

osim.Logger.removeFileSink()
osim.Logger.setLevelString("error")
data = sys.argv[1]
rel = "opensim-gait2354/OutputReference/subject01_simbody.osim"
model = osim.Model(os.path.join(data, rel))
model.updForceSet().clearAndDestroy()
coords = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
names = [c.getName() for c in coords]
for n in names:
    act = osim.CoordinateActuator(n)
    act.setName("act_" + n)
    act.setOptimalForce(1.0)
    model.addForce(act)
variants = [("child", "ground"), ("child", "child"), ("parent", "parent")]
analyses = []
for on, expr in variants:
    jr = osim.JointReaction()
    jr.setName("jr_%s_%s" % (on, expr))
    jn = osim.ArrayStr(); jn.append("all")
    ob = osim.ArrayStr(); ob.append(on)
    ef = osim.ArrayStr(); ef.append(expr)
    jr.setJointNames(jn); jr.setOnBody(ob); jr.setInFrame(ef)
    model.addAnalysis(jr)
    analyses.append(jr)
s = model.initSystem()
coords = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
for c in coords:
    c.setLocked(s, False)
    c.setClamped(s, False)
nu = s.getNU()
uidx = {}
for c in coords:
    for k in coords:
        k.setSpeedValue(s, 0.0)
    c.setSpeedValue(s, 1.0)
    u = [s.getU().get(i) for i in range(nu)]
    uidx[c.getName()] = int(np.argmax(np.abs(u)))
acts = {n: osim.CoordinateActuator.safeDownCast(model.getForceSet().get("act_" + n)) for n in names}
solver = osim.InverseDynamicsSolver(model)
rng = np.random.default_rng(15)
cases = []
for k in range(6):
    s.setTime(0.01 * k)
    q = {}
    for c in coords:
        lo, hi = c.getRangeMin(), c.getRangeMax()
        if c.getMotionType() == 1:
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
    for n in names:
        acts[n].overrideActuation(s, True)
        acts[n].setOverrideActuation(s, 0.0)
    model.realizeVelocity(s)
    ud = osim.Vector(nu, 0.0)
    for n in names:
        ud.set(uidx[n], udot[n])
    tau = solver.solve(s, ud)
    taus = {n: float(tau.get(uidx[n])) for n in names}
    for n in names:
        acts[n].setOverrideActuation(s, taus[n])
    model.realizeAcceleration(s)
    udc = {n: float(s.getUDot().get(uidx[n])) for n in names}
    case = {"q": q, "u": u, "udot": udot, "udot_check": udc, "tau": taus}
    for (on, expr), jr in zip(variants, analyses):
        if k == 0:
            jr.begin(s)
        else:
            jr.step(s, k)
    cases.append(case)
osim.IO.SetPrecision(17)  # the .sto printed with full double precision (default: 8 decimals)
for (on, expr), jr in zip(variants, analyses):
    key = "%s_in_%s" % (on, expr)
    with tempfile.TemporaryDirectory() as tmp:
        jr.printResults("r", tmp, -1, ".sto")
        path = [os.path.join(tmp, f) for f in os.listdir(tmp) if jr.getName() in f][0]
        table = osim.TimeSeriesTable(path)
        labels = list(table.getColumnLabels())
        for k, case in enumerate(cases):
            row = table.getRowAtIndex(k)
            out = {}
            for i, lab in enumerate(labels):
                # <joint>_on_<body>_in_<frame>_<fx|fy|fz|mx|my|mz|px|py|pz>
                j = lab.split("_on_")[0]
                comp = lab.rsplit("_", 1)[1]
                out.setdefault(j, {})[comp] = float(row[i])
            case[key] = out
print(json.dumps({"opensim_version": osim.GetVersionAndDate(), "model": rel,
                  "coordinates": names, "cases": cases}, indent=0))
