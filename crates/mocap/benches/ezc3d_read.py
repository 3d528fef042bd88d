#!/usr/bin/env python3
"""ezc3d's read time on the file of benches/c3d_read.rs (median of N reads, file included).

    /work/venv/bin/python crates/mocap/benches/ezc3d_read.py /work/shared/data [N]
"""
import os, statistics, sys, time
import ezc3d

root = sys.argv[1]
n = int(sys.argv[2]) if len(sys.argv) > 2 else 30
path = os.path.join(root, "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d")
size = os.path.getsize(path)
c = ezc3d.c3d(path)
frames = c["data"]["points"].shape[2]
for label, kw in [("ezc3d.c3d(path)", {}), ("ezc3d.c3d(path, extract_forceplat_data=True)", {"extract_forceplat_data": True})]:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        ezc3d.c3d(path, **kw)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    print(f"{label}: median {med * 1e3:.2f} ms over {n} reads; {size / med / 1e6:.1f} MB/s; {frames / med:.0f} frames/s")
