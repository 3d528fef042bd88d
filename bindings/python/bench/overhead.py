"""The Python module's overhead (docs/performance.md, "Python module"):

1. ``model.rnea`` over 10 000 frames of ``sample:planar7`` from Python, to set beside the Rust
   loop over the same frames (``cargo bench -p exodyn-dynamics --bench frames``);
2. ``exodyn.read_c3d`` of the largest shared C3D beside ezc3d's Python reader (``ezc3d.c3d``)
   in the same process.

Run: ``python bindings/python/bench/overhead.py [PATH.c3d]`` (ezc3d optional: ``pip install
ezc3d``). Prints the minimum and median of repeated runs, wall and process CPU time.
"""

import pathlib
import statistics
import sys
import time

import numpy as np

import exodyn


def timed(fn, repeat):
    wall, cpu = [], []
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    return min(wall), statistics.median(wall), min(cpu)


def report(name, t, n=None):
    per = f", {1e9 * t[0] / n:.0f} ns/frame" if n else ""
    print(f"{name}: min {1e3 * t[0]:.3f} ms, median {1e3 * t[1]:.3f} ms wall, "
          f"min {1e3 * t[2]:.3f} ms CPU{per}")


model = exodyn.Model.from_file("sample:planar7")
n = 10_000
rng = np.random.default_rng(7)
q = rng.uniform(-1, 1, (n, model.nq))
v = rng.uniform(-2, 2, (n, model.nv))
a = rng.uniform(-5, 5, (n, model.nv))
model.rnea(q, v, a)
report("model.rnea, planar7, 10 000 frames", timed(lambda: model.rnea(q, v, a), 200), n)

def shared_data():
    """``$EXODYN_SHARED_DATA``, or ``shared/data`` found walking up from the repository."""
    import os
    if os.environ.get("EXODYN_SHARED_DATA"):
        return pathlib.Path(os.environ["EXODYN_SHARED_DATA"])
    for d in pathlib.Path(__file__).resolve().parents:
        if (d / "shared" / "data" / "SOURCES.md").is_file():
            return d / "shared" / "data"
    return pathlib.Path("shared/data")


default = shared_data() / "c3d-org-samples/sample_00/Vicon Motion Systems" \
    / "pyCGM2 lower limb CGM24 Walking01.c3d"
path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else default
if not path.is_file():
    sys.exit(f"no C3D at {path}")
print(f"C3D: {path.name}, {path.stat().st_size} bytes")
t_ours = timed(lambda: exodyn.read_c3d(path), 50)
report("exodyn.read_c3d", t_ours)
try:
    import ezc3d
except ImportError:
    sys.exit("ezc3d not installed: no comparison")
t_ez = timed(lambda: ezc3d.c3d(str(path)), 20)
report("ezc3d.c3d", t_ez)
# The same numbers: ezc3d's points are (4, markers, frames) in the file's units.
ours = exodyn.read_c3d(path).markers
theirs = ezc3d.c3d(str(path))["data"]["points"][:3].transpose(2, 1, 0)
same = np.allclose(np.nan_to_num(ours), np.nan_to_num(theirs), atol=1e-3, equal_nan=True)
print(f"ezc3d / exodyn (min wall): {t_ez[0] / t_ours[0]:.1f}x; markers agree: {same}")
