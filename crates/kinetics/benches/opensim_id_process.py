"""Times the Gait2354 inverse-dynamics run end to end, whole process against whole process:
the `exodyn id ... --opensim-compat` command against OpenSim 4.6's Inverse Dynamics Tool run
from its own setup file in a fresh Python process (interpreter start, `import opensim`, model
load, tool run, STO write), and, for reference, OpenSim's model load + tool run inside one warm
Python process (what docs/performance.md compared with before). For docs/performance.md
"OpenSim inverse dynamics". Not run by cargo; run by hand after `cargo build --release`:

    /work/venv/bin/python crates/kinetics/benches/opensim_id_process.py \
        target/release/exodyn /work/shared/data/opensim-gait2354 [runs]

Further exodyn binaries may follow the run count (e.g. an earlier build, to compare builds in
the same session); they are timed in the same alternation and reported by their path.

The runs of the processes alternate, so all see the same machine load. Wall time by
time.perf_counter around subprocess.run; CPU time (user + sys) from RUSAGE_CHILDREN deltas.
The first run of each is dropped (cold page cache). Prints median and minimum of each, in ms.
"""
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

exodyn = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "target/release/exodyn")
data = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else "/work/shared/data/opensim-gait2354")
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 21
others = [os.path.abspath(p) for p in sys.argv[4:]]
work = tempfile.mkdtemp(prefix="osim_id_proc_")
ref = os.path.join(data, "OutputReference")

# OpenSim's setup file with the inputs the comparison uses (OutputReference IK and model).
with open(os.path.join(data, "subject01_Setup_InverseDynamics.xml")) as f:
    setup = f.read()
for tag, value in [
    ("results_directory", work),
    ("model_file", os.path.join(ref, "subject01_simbody.osim")),
    ("external_loads_file", os.path.join(data, "subject01_walk1_grf.xml")),
    ("coordinates_file", os.path.join(ref, "subject01_walk1_ik.mot")),
]:
    start = setup.index(f"<{tag}>")
    end = setup.index(f"</{tag}>", start)
    setup = setup[: start + len(tag) + 2] + f" {value} " + setup[end:]
setup_path = os.path.join(work, "setup_id.xml")
with open(setup_path, "w") as f:
    f.write(setup)

opensim_cmd = [
    sys.executable,
    "-c",
    "import opensim as osim; osim.Logger.setLevelString('error'); "
    f"osim.InverseDynamicsTool({setup_path!r}).run()",
]
exodyn_cmd = [
    exodyn, "id",
    "--model", os.path.join(ref, "subject01_simbody.osim"),
    "--coordinates", os.path.join(ref, "subject01_walk1_ik.mot"),
    "--external-loads", os.path.join(data, "subject01_walk1_grf.xml"),
    "--lowpass-hz", "6", "--start", "0.4", "--end", "1.6", "--opensim-compat",
    "-o", os.path.join(work, "exodyn_id.sto"), "--force",
]


def timed(cmd):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=work)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall * 1e3, cpu * 1e3


times = {"exodyn": [], "opensim": []}
for p in others:
    times[p] = []
for _ in range(runs):
    times["exodyn"].append(timed(exodyn_cmd))
    times["opensim"].append(timed(opensim_cmd))
    for p in others:
        times[p].append(timed([p] + exodyn_cmd[1:]))

print(f"load average before/after: {os.getloadavg()}")
for name, t in times.items():
    wall = [w for w, _ in t[1:]]
    cpu = [c for _, c in t[1:]]
    print(
        f"{name:8} process: wall median {statistics.median(wall):8.1f} ms (min {min(wall):7.1f}), "
        f"CPU median {statistics.median(cpu):8.1f} ms (min {min(cpu):7.1f}), {len(wall)} runs"
    )
w_e = statistics.median(w for w, _ in times["exodyn"][1:])
w_o = statistics.median(w for w, _ in times["opensim"][1:])
print(f"ratio of wall medians, OpenSim / exodyn: {w_o / w_e:.0f}x")
for p in others:
    w_p = statistics.median(w for w, _ in times[p][1:])
    print(f"ratio of wall medians, OpenSim / {p}: {w_o / w_p:.0f}x")

# Both wrote the same 23 columns. exodyn writes them in the order of the example's reference
# file (OutputReference/ResultsInverseDynamics, tree order); OpenSim 4.6 itself writes another.
with open(os.path.join(work, "inverse_dynamics.sto")) as f:
    osim_header = [l for l in f.read().splitlines() if l.startswith("time")][0].split("\t")
with open(os.path.join(work, "exodyn_id.sto")) as f:
    exo_header = [l for l in f.read().splitlines() if l.startswith("time")][0].split("\t")
assert sorted(osim_header) == sorted(exo_header), (osim_header, exo_header)
same = "in the same order" if osim_header == exo_header else "(OpenSim 4.6 orders them differently)"
print(f"both wrote the same {len(exo_header) - 1} columns {same}")
shutil.rmtree(work)
