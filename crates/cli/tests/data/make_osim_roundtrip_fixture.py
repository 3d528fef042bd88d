"""OpenSim 4.6 side of `crates/cli/tests/osim_roundtrip.rs` (run outside the repository; the
Rust tests never need Python).

    python -m venv venv && venv/bin/pip install opensim==4.6
    exodyn scale --setup $DATA/opensim-gait2354/subject01_Setup_Scale.xml \
        --model $DATA/opensim-gait2354/Models/gait2354_simbody.osim \
        --markers crates/kinetics/tests/data/gait2354_scale_markers.xml -o s1.osim
    venv/bin/python make_osim_roundtrip_fixture.py s1.osim osim_scaled_opensim46.json

Opens the model written by `exodyn scale` in OpenSim, builds its system, and records in the
default pose: every marker's location in ground [m], every body's mass [kg], mass centre [m,
body frame] and inertia about the mass centre (Ixx Iyy Izz Ixy Ixz Iyz) [kg m^2], the total
mass and whole-body mass centre [m, ground]; then every marker's location in a second pose that
moves every coordinate (`pose`, rad or m), with the sha256 of the file OpenSim read (after its leading comment).
"""
import hashlib
import json
import sys

import opensim as osim

path = sys.argv[1]
raw = open(path, "rb").read()
body = raw.split(b"-->", 1)[1] if raw.lstrip().startswith(b"<?xml") and b"-->" in raw else raw
model = osim.Model(path)
state = model.initSystem()
markers = {}
for m in model.getMarkerSet():
    p = m.getLocationInGround(state)
    markers[m.getName()] = [p.get(0), p.get(1), p.get(2)]
bodies = {}
for b in model.getBodySet():
    c = b.getMassCenter()
    i = b.getInertia()
    mo, pr = i.getMoments(), i.getProducts()
    bodies[b.getName()] = {
        "mass": b.getMass(),
        "com": [c.get(0), c.get(1), c.get(2)],
        "inertia": [mo.get(0), mo.get(1), mo.get(2), pr.get(0), pr.get(1), pr.get(2)],
    }
com = model.calcMassCenterPosition(state)
# a second, non-default pose: coordinate k at lo + (hi - lo) * (0.3 + 0.4 * frac(0.37 k)) of its
# range (translations: default + 0.1 m * (frac - 0.5)), constraints not enforced
posed = {}
cs = model.getCoordinateSet()
for k in range(cs.getSize()):
    c = cs.get(k)
    f = (0.37 * k) % 1.0
    if c.getMotionType() == 2:  # translational
        v = c.getDefaultValue() + 0.1 * (f - 0.5)
    else:
        lo, hi = max(c.getRangeMin(), -3.0), min(c.getRangeMax(), 3.0)
        v = lo + (hi - lo) * (0.3 + 0.4 * f)
    c.setValue(state, v, False)
    posed[c.getName()] = v
model.realizePosition(state)
posed_markers = {}
for m in model.getMarkerSet():
    p = m.getLocationInGround(state)
    posed_markers[m.getName()] = [p.get(0), p.get(1), p.get(2)]
coords = [c.getName() for c in model.getCoordinateSet()]
open(sys.argv[2], "w").write(json.dumps({
    "opensim_version": osim.__version__,
    # the file after its leading provenance comment (which names paths and the command line)
    "model_body_sha256": hashlib.sha256(body).hexdigest(),
    "total_mass": model.getTotalMass(state),
    "mass_center": [com.get(0), com.get(1), com.get(2)],
    "coordinates": coords,
    "markers": markers,
    "pose": posed,
    "posed_markers": posed_markers,
    "bodies": bodies,
}, indent=1) + "\n")
