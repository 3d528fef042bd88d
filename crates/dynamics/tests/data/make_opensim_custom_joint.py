"""Reference pose of an OpenSim 4.6 CustomJoint (non-orthogonal rotation axes, one linear
coordinate per transform axis), for crates/dynamics/tests/opensim_custom_joint.rs.

Run: /work/venv/bin/python crates/dynamics/tests/data/make_opensim_custom_joint.py > crates/dynamics/tests/data/opensim_custom_joint.txt
Prints the coordinates, then the child body's rotation R (row-major) and origin p in ground,
and (to stderr) checks of the body-fixed and space-fixed readings of the rotation sequence.
"""
import opensim as osim, numpy as np, sys
m = osim.Model()
g = m.getGround()
b = osim.Body("b", 1.0, osim.Vec3(0), osim.Inertia(0.1,0.1,0.1))
st = osim.SpatialTransform()
axes = [(0.3,0.5,0.8),(1,0,0.2),(0,1,0.1),(1,0,0),(0,1,0),(0,0,1)]
names = ["c0","c1","c2","c3","c4","c5"]
funcs = []
for i,ax in enumerate(axes):
    ta = st.updTransformAxis(i)
    ta.setAxis(osim.Vec3(*ax))
    ta.append_coordinates(names[i])
    f = osim.LinearFunction(1.0, 0.0)
    funcs.append(f)
    ta.set_function(f)
print("st ok", file=sys.stderr)
j = osim.CustomJoint("j", g, osim.Vec3(0), osim.Vec3(0), b, osim.Vec3(0), osim.Vec3(0), st)
print("joint ok", file=sys.stderr)
m.addBody(b)
m.addJoint(j)
s = m.initSystem()
print("init ok", file=sys.stderr)
vals=[0.4,-0.7,1.1,0.05,-0.1,0.2]
cs = m.getCoordinateSet()
for i in range(cs.getSize()):
    print(cs.get(i).getName(), file=sys.stderr)
for i,n in enumerate(names):
    cs.get(n).setValue(s, vals[i], False)
m.realizePosition(s)
X = b.getTransformInGround(s)
R = np.array([[X.R().get(i,j) for j in range(3)] for i in range(3)])
p = np.array([X.p().get(i) for i in range(3)])
def rot(a, t):
    a = np.array(a, float); a /= np.linalg.norm(a)
    K = np.array([[0,-a[2],a[1]],[a[2],0,-a[0]],[-a[1],a[0],0]])
    return np.eye(3) + np.sin(t)*K + (1-np.cos(t))*K@K
Rm = rot(axes[0],vals[0]) @ rot(axes[1],vals[1]) @ rot(axes[2],vals[2])
pm = sum(vals[3+k]*np.array(axes[3+k],float)/np.linalg.norm(axes[3+k]) for k in range(3))
print("q", " ".join(repr(v) for v in vals)); print("R", " ".join(repr(float(v)) for v in R.reshape(-1))); print("p", " ".join(repr(float(v)) for v in p))
print("body-fixed err R", np.abs(R-Rm).max(), "p", np.abs(p-pm).max(), file=sys.stderr)
Rs = rot(axes[2],vals[2]) @ rot(axes[1],vals[1]) @ rot(axes[0],vals[0])
print("space-fixed err", np.abs(R-Rs).max(), file=sys.stderr)
