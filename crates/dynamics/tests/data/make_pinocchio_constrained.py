"""Reference constrained forward dynamics of `samples::spatial21` from Pinocchio 4.1.0.

Run once, outside the repository's build, from a scratch virtualenv (`pip install pin`):
    python make_pinocchio_constrained.py > pinocchio_constrained.json
The chain is built as in ../../benches/pinocchio_reference.py (exactly as
`exodyn_model::samples::spatial21_spec`). Two cases, each on 4 seeded states:
  * `point`: the point (0.4, 0, 0) of the last link held on the ground (CONTACT_3D),
  * `frame`: that point and the link's orientation held (CONTACT_6D),
both LOCAL_WORLD_ALIGNED, anchored where they are at q, no Baumgarte correction. v is projected
onto J v = 0 (a consistent state, where the 6-D contact's spatial and classical accelerations
agree). Stored: q, v, tau, ddq = pinocchio.constraintDynamics(...) and lambda = data.lambda_c
(world-aligned force [N], then for `frame` the moment [N m]: Pinocchio orders linear, angular).
"""
import json, os, sys
import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../benches"))
from pinocchio_reference import build  # noqa: E402

model = build("spatial21")
data = model.createData()
jid = model.njoints - 1
pl = pin.SE3(np.eye(3), np.array([0.4, 0.0, 0.0]))
rng = np.random.default_rng(20261222)
out = {"tool": "pinocchio " + pin.__version__, "model": "spatial21", "point": [0.4, 0.0, 0.0],
       "cases": {}}
for case, ctype, rows in [("point", pin.ContactType.CONTACT_3D, 3),
                          ("frame", pin.ContactType.CONTACT_6D, 6)]:
    states = []
    for k in range(4):
        q = rng.uniform(-1.5, 1.5, model.nq)
        v = rng.uniform(-1, 1, model.nv)
        tau = rng.uniform(-3, 3, model.nv)
        pin.forwardKinematics(model, data, q)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J6 = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL)
        R = data.oMi[jid].rotation
        Jl = R @ (J6[:3] - pin.skew(pl.translation) @ J6[3:])
        Ja = R @ J6[3:]
        J = Jl if rows == 3 else np.vstack([Jl, Ja])
        v = v - np.linalg.pinv(J) @ (J @ v)
        anchor = data.oMi[jid] * pl
        cm = pin.RigidConstraintModel(ctype, model, jid, pl, 0, anchor,
                                      pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        cms = pin.StdVec_RigidConstraintModel(); cms.append(cm)
        cds = pin.StdVec_RigidConstraintData(); cds.append(cm.createData())
        pin.initConstraintDynamics(model, data, cms, cds)
        prox = pin.ProximalSettings(1e-14, 1e-12, 20)
        ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds, prox)
        states.append({"q": q.tolist(), "v": v.tolist(), "tau": tau.tolist(),
                       "ddq": ddq.tolist(), "lambda": data.lambda_c.tolist()})
    out["cases"][case] = states
print(json.dumps(out, indent=1))
