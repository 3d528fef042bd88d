"""Peer timing for docs/performance.md, "Signal processing": the same work as
benches/filter.rs with scipy, on the same machine, right after the criterion run.
    /work/venv/bin/python crates/signal/benches/scipy_peer.py
Prints the median of 7 repeats (timeit) per case in milliseconds.
"""
import math, timeit
import numpy as np
from scipy import signal
from scipy.interpolate import make_interp_spline, make_smoothing_spline
import scipy

RATE, N, CH = 100.0, 1000, 100
rng = np.random.default_rng(3)
t = np.arange(N) / RATE
data = np.stack([np.sin(2 * np.pi * (0.5 + 0.01 * c) * t) + 0.05 * rng.random(N) for c in range(CH)])
C = (2 ** 0.5 - 1) ** 0.25
fd = RATE / math.pi * math.atan(math.tan(math.pi * 6.0 / RATE) / C)
sos = signal.butter(2, fd, fs=RATE, output="sos")

def med(stmt, number):
    return 1e3 * np.median(timeit.repeat(stmt, number=number, repeat=7)) / number

print("scipy", scipy.__version__, "numpy", np.__version__)
print("sosfiltfilt, 100 channels one by one: %.3f ms" % med(lambda: [signal.sosfiltfilt(sos, ch) for ch in data], 5))
print("sosfiltfilt, 100 channels in one call (axis=1): %.3f ms" % med(lambda: signal.sosfiltfilt(sos, data, axis=1), 10))
bc = ([(3, 0.0), (4, 0.0)], [(3, 0.0), (4, 0.0)])
def quintic():
    s = make_interp_spline(t, data[0], k=5, bc_type=bc)
    return s.derivative(2)(t).sum()
print("natural quintic interpolation + 2nd derivative at 1000 points: %.3f ms" % med(quintic, 5))
print("cubic smoothing spline with GCV, 1000 points: %.3f ms" % med(lambda: make_smoothing_spline(t, data[0]), 3))

# OpenSim 4.6: Storage.lowpassIIR on the same 100 channels (exactly uniform times i/128 s so
# that OpenSim does not resample first; padding excluded, as in the exodyn case).
try:
    import opensim as osim
    def make_storage():
        st = osim.Storage()
        labels = osim.ArrayStr(); labels.append("time")
        for c in range(CH):
            labels.append("c%d" % c)
        st.setColumnLabels(labels)
        for i in range(N):
            v = osim.Vector(CH, 0.0)
            for c in range(CH):
                v.set(c, float(data[c, i]))
            st.append(i / 128.0, v)
        return st
    base = make_storage()
    def run():
        s = osim.Storage(base)
        s.lowpassIIR(6.0)
    print("OpenSim %s Storage.lowpassIIR, 100 channels (copy of the storage included): %.3f ms" % (osim.GetVersion(), med(run, 3)))
    print("OpenSim Storage copy alone: %.3f ms" % med(lambda: osim.Storage(base), 3))
except ImportError:
    pass
