"""Reference inverse dynamics of tests/data/leg.urdf from Pinocchio 4.1.0 (pip `pin`).

Run once, outside the repository's build, from a scratch virtualenv:
    python make_urdf_pinocchio.py > leg_pinocchio.json
States are drawn with a fixed seed; every joint's q, v, a and tau are stored by joint name in
exodyn's coordinates (free joint q = tx ty tz qw qx qy qz; continuous joint q = angle), so the
Rust test needs no knowledge of Pinocchio's layout.
"""
import json, os
import numpy as np
import pinocchio as pin

here = os.path.dirname(os.path.abspath(__file__))
model = pin.buildModelFromUrdf(os.path.join(here, "leg.urdf"))
data = model.createData()
rng = np.random.default_rng(20261212)
states = []
for k in range(8):
    q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    q = pin.normalize(model, q)
    v = rng.uniform(-2, 2, model.nv)
    a = rng.uniform(-5, 5, model.nv)
    tau = pin.rnea(model, data, q, v, a)
    joints = {}
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        name = model.names[jid]
        qi = q[j.idx_q:j.idx_q + j.nq]
        if j.shortname() == "JointModelFreeFlyer":
            qx = [qi[0], qi[1], qi[2], qi[6], qi[3], qi[4], qi[5]]
        elif j.nq == 2 and j.nv == 1:  # continuous: (cos, sin)
            qx = [float(np.arctan2(qi[1], qi[0]))]
        else:
            qx = list(qi)
        joints[name] = {
            "kind": j.shortname(),
            "q": [float(x) for x in qx],
            "v": [float(x) for x in v[j.idx_v:j.idx_v + j.nv]],
            "a": [float(x) for x in a[j.idx_v:j.idx_v + j.nv]],
            "tau": [float(x) for x in tau[j.idx_v:j.idx_v + j.nv]],
        }
    states.append(joints)
print(json.dumps({"tool": "pinocchio " + pin.__version__, "gravity": list(model.gravity.linear),
                  "states": states}, indent=1))
