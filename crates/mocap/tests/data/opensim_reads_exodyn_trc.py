"""OpenSim 4.6 reads TRC files written by exodyn (interoperability check, run once):
    exodyn convert ../shared/data/btkdata/Input/C3DSamples/others/Gait.c3d gaitall.trc
    exodyn convert ../shared/data/btkdata/Input/TRCSamples/Gait.trc gaitbtk.trc
    /work/venv/bin/python crates/mocap/tests/data/opensim_reads_exodyn_trc.py gaitall.trc gaitbtk.trc
Prints rows, markers, the number of missing points and the sum of all present coordinates, as
OpenSim's TimeSeriesTableVec3 (TRCFileAdapter) reads them; the values are in
tests/trc_files.rs::opensim_reads_what_exodyn_writes. Before exodyn wrote one extra tab after a
trailing gap, OpenSim rejected such lines ("Unexpected number of columns").
"""
import math, sys
import opensim as osim
for f in sys.argv[1:]:
    t = osim.TimeSeriesTableVec3(f)
    n, m = t.getNumRows(), t.getNumColumns()
    nan, s = 0, 0.0
    for j in range(m):
        col = t.getDependentColumnAtIndex(j)
        for i in range(n):
            v = col[i]
            if math.isnan(v[0]):
                nan += 1
            else:
                s += v[0] + v[1] + v[2]
    print(f, n, m, nan, repr(s))
