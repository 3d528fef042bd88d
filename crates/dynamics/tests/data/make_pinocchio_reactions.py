"""Joint reactions (Pinocchio's data.f after rnea) on random URDF trees, for tests/joint_reactions.rs.

Run once (never by the tests), from a scratch virtualenv with `pip install pin` (Pinocchio 4.1.0):
    python make_pinocchio_reactions.py > pinocchio_reactions.json
Three random trees (seeded numpy generator 15): 7, 9 and 12 links, each link's parent drawn among
the links before it; joints revolute, continuous, prismatic or fixed with random axes, origins
(xyz, rpy) and inertials (mass, com, rotated inertia); tree 2 has a floating root. Per tree the
URDF text and 4 random states (q, v, a per joint in exodyn's coordinates, as make_urdf_pinocchio.py
stores them) with data.f[i] = (fx fy fz mx my mz) for every moving joint: the wrench transmitted by
the joint to its child, in the joint frame (the child link frame), moment about the joint origin.
"""
import json
import numpy as np
import pinocchio as pin

rng = np.random.default_rng(15)

def f(x):
    return " ".join("%.6f" % v for v in x)

def inertial():
    m = rng.uniform(0.3, 8.0)
    d = rng.uniform(0.01, 0.2, 3)
    # a valid rotated inertia: principal moments obeying the triangle inequality
    a, b = sorted(rng.uniform(0.01, 0.2, 2))
    p = [a, b, rng.uniform(b - a + 0.001, a + b - 0.001)]
    return ('<inertial><origin xyz="%s" rpy="%s"/><mass value="%.6f"/>'
            '<inertia ixx="%.6f" ixy="0" ixz="0" iyy="%.6f" iyz="0" izz="%.6f"/></inertial>'
            % (f(rng.uniform(-0.15, 0.15, 3)), f(rng.uniform(-1, 1, 3)), m, p[0], p[1], p[2]))

def tree(n, floating):
    links = ['<link name="l0">%s</link>' % inertial()]
    joints = []
    if floating:
        links.insert(0, '<link name="base"/>')
        joints.append('<joint name="root" type="floating"><parent link="base"/><child link="l0"/></joint>')
    for i in range(1, n):
        p = int(rng.integers(0, i))
        kind = rng.choice(["revolute", "revolute", "continuous", "prismatic", "fixed"])
        ax = rng.normal(size=3); ax /= np.linalg.norm(ax)
        lim = '<limit lower="-3" upper="3" effort="100" velocity="10"/>' if kind in ("revolute", "prismatic") else ""
        joints.append('<joint name="j%d" type="%s"><parent link="l%d"/><child link="l%d"/>'
                      '<origin xyz="%s" rpy="%s"/><axis xyz="%s"/>%s</joint>'
                      % (i, kind, p, i, f(rng.uniform(-0.4, 0.4, 3)), f(rng.uniform(-1.5, 1.5, 3)), f(ax), lim))
        links.append('<link name="l%d">%s</link>' % (i, inertial()))
    return '<?xml version="1.0"?>\n<robot name="tree%d">\n%s\n%s\n</robot>\n' % (n, "\n".join(links), "\n".join(joints))

out = {"tool": "pinocchio " + pin.__version__, "trees": []}
for n, floating in [(7, False), (9, False), (12, True)]:
    urdf = tree(n, floating)
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    states = []
    for k in range(4):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        q = pin.normalize(model, q)
        v = rng.uniform(-2, 2, model.nv)
        a = rng.uniform(-5, 5, model.nv)
        pin.rnea(model, data, q, v, a)
        joints = {}
        for jid in range(1, model.njoints):
            j = model.joints[jid]
            qi = q[j.idx_q:j.idx_q + j.nq]
            if j.shortname() == "JointModelFreeFlyer":
                qx = [qi[0], qi[1], qi[2], qi[6], qi[3], qi[4], qi[5]]
            elif j.nq == 2 and j.nv == 1:
                qx = [float(np.arctan2(qi[1], qi[0]))]
            else:
                qx = list(qi)
            fj = data.f[jid]
            joints[model.names[jid]] = {
                "q": [float(x) for x in qx],
                "v": [float(x) for x in v[j.idx_v:j.idx_v + j.nv]],
                "a": [float(x) for x in a[j.idx_v:j.idx_v + j.nv]],
                "f": [float(x) for x in list(fj.linear) + list(fj.angular)],
            }
        states.append(joints)
    out["trees"].append({"urdf": urdf, "gravity": list(model.gravity.linear), "states": states})
print(json.dumps(out, indent=0))
