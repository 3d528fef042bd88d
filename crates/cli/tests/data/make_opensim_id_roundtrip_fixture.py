"""OpenSim 4.6 side of `zup_trial_round_trips_through_opensim_id` in
`crates/cli/tests/osim_roundtrip.rs` (run outside the repository; the Rust tests never need
Python).

    EXODYN_ROUNDTRIP_OUT=/tmp/rt cargo test -p exodyn-cli --test osim_roundtrip
    # (the id comparison fails until the fixture exists; the files it needs are written first)
    venv/bin/pip install opensim==4.6
    venv/bin/python make_opensim_id_roundtrip_fixture.py /tmp/rt/id $DATA/opensim-gait2354

In DIR (written by the test): walk.trc (`exodyn convert walk_zup.c3d walk.trc --frame opensim`),
walk_grf.mot and walk_grf.xml (`exodyn grf walk_zup.c3d --frame opensim --external-loads ...`).
This script runs OpenSim's Inverse Kinematics on walk.trc with gait2354's scaled model
(subject01_simbody.osim) and its IK setup's marker tasks, 0.4-1.6 s, then OpenSim's Inverse
Dynamics on that IK result with exodyn's walk_grf.xml (muscles excluded, coordinates low-pass
6 Hz, as gait2354's own ID setup), and writes next to this script:
  roundtrip_walk_ik_opensim46.mot   the IK result (ID input)
  roundtrip_setup_id_opensim46.xml  the ID setup OpenSim ran (printed by OpenSim; relative names)
  roundtrip_id_opensim46.sto        OpenSim's generalized forces
"""
import os
import shutil
import sys

import opensim as osim

work, data = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
shutil.copy(os.path.join(data, "OutputReference", "subject01_simbody.osim"), os.path.join(work, "subject01_simbody.osim"))
os.chdir(work)

ik = osim.InverseKinematicsTool(os.path.join(data, "subject01_Setup_IK.xml"))
ik.setName("walk")
# names in the IK setup resolve against the setup's folder: give absolute ones
ik.set_model_file(os.path.abspath("subject01_simbody.osim"))
ik.setMarkerDataFileName(os.path.abspath("walk.trc"))
ik.setStartTime(0.4)
ik.setEndTime(1.6)
ik.setOutputMotionFileName(os.path.abspath("walk_ik.mot"))
ik.set_results_directory(os.path.abspath("."))
ik.run()

idt = osim.InverseDynamicsTool()
idt.setName("walk")
idt.setModelFileName("subject01_simbody.osim")
idt.setCoordinatesFileName("walk_ik.mot")
idt.setExternalLoadsFileName("walk_grf.xml")
idt.setStartTime(0.4)
idt.setEndTime(1.6)
idt.setLowpassCutoffFrequency(6.0)
excl = osim.ArrayStr()
excl.append("Muscles")
idt.setExcludedForces(excl)
idt.setResultsDir(".")
idt.setOutputGenForceFileName("id_opensim.sto")
idt.printToXML("setup_id.xml")
idt = osim.InverseDynamicsTool("setup_id.xml")
idt.run()

shutil.copy("walk_ik.mot", os.path.join(here, "roundtrip_walk_ik_opensim46.mot"))
shutil.copy("setup_id.xml", os.path.join(here, "roundtrip_setup_id_opensim46.xml"))
shutil.copy("id_opensim.sto", os.path.join(here, "roundtrip_id_opensim46.sto"))
print("OpenSim", osim.__version__, "IK and ID written")
