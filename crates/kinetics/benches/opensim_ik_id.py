"""Times OpenSim 4.6's InverseKinematicsTool + InverseDynamicsTool on the Gait2354 example
(shared/data/opensim-gait2354: subject01_simbody.osim, subject01_walk1.trc, the example's setup
XMLs), for docs/performance.md "Gait analysis". Not run by cargo; run by hand:

    /work/venv/bin/python crates/kinetics/benches/opensim_ik_id.py /work/shared/data/opensim-gait2354

IK runs over the whole trial (all frames of the .trc) with the example's task set (weights,
accuracy 1e-5, constraint weight 20); ID then runs over the same frames with the example's
external loads and the 6 Hz coordinate filter. Both tools write their outputs to a temporary
folder. Prints frames, markers and the best of 5 wall times of each tool (seconds).
"""
import os
import shutil
import sys
import tempfile
import time

import opensim as osim

data = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "/work/shared/data/opensim-gait2354")
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
osim.Logger.removeFileSink()
osim.Logger.setLevelString("error")
work = tempfile.mkdtemp(prefix="osim_ikid_")
for f in ["subject01_walk1.trc", "subject01_walk1_grf.mot", "subject01_walk1_grf.xml",
          "subject01_Setup_IK.xml", "subject01_Setup_InverseDynamics.xml"]:
    shutil.copy(os.path.join(data, f), work)
shutil.copy(os.path.join(data, "OutputReference", "subject01_simbody.osim"), work)
os.chdir(work)

markers = osim.MarkerData("subject01_walk1.trc")
t0, t1 = markers.getStartFrameTime(), markers.getLastFrameTime()
n_frames, n_markers = markers.getNumFrames(), markers.getNumMarkers()

ik_times, id_times = [], []
for _ in range(repeats):
    model = osim.Model("subject01_simbody.osim")  # keep the reference (PEERS.md)
    ik = osim.InverseKinematicsTool("subject01_Setup_IK.xml")
    ik.setModel(model)
    ik.setMarkerDataFileName("subject01_walk1.trc")
    ik.setStartTime(t0)
    ik.setEndTime(t1)
    ik.setOutputMotionFileName("ik.mot")
    ik.setResultsDir(work)
    start = time.perf_counter()
    ik.run()
    ik_times.append(time.perf_counter() - start)

    model2 = osim.Model("subject01_simbody.osim")
    idt = osim.InverseDynamicsTool("subject01_Setup_InverseDynamics.xml")
    idt.setModel(model2)
    idt.setCoordinatesFileName("ik.mot")
    idt.setExternalLoadsFileName("subject01_walk1_grf.xml")
    idt.setStartTime(t0)
    idt.setEndTime(t1)
    idt.setResultsDir(work)
    idt.setOutputGenForceFileName("id.sto")
    start = time.perf_counter()
    idt.run()
    id_times.append(time.perf_counter() - start)

ik_used = sum(1 for i in range(ik.get_IKTaskSet().getSize())
              if ik.get_IKTaskSet().get(i).getApply()
              and ik.get_IKTaskSet().get(i).getConcreteClassName() == "IKMarkerTask")
print(f"frames {n_frames} markers_in_file {n_markers} marker_tasks {ik_used} dofs {model.getNumCoordinates()}")
print(f"IK best {min(ik_times):.4f} s  all {[round(t, 4) for t in ik_times]}")
print(f"ID best {min(id_times):.4f} s  all {[round(t, 4) for t in id_times]}")
print(f"IK+ID best {min(ik_times) + min(id_times):.4f} s; IK per frame {min(ik_times) / n_frames * 1e3:.3f} ms")
shutil.rmtree(work)
