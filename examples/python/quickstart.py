"""exodyn from Python: dynamics over frames, a surrogate, a linkage, and (given a C3D walk)
the whole gait analysis. Needs only `pip install ./bindings/python`; run from anywhere:

    python examples/python/quickstart.py [TRIAL.c3d MASS_KG HEIGHT_M]
"""

import sys
import time

import numpy as np

import exodyn

# 1. Inverse dynamics over 10 000 frames of the planar 7-link reference chain.
model = exodyn.Model.from_file("sample:planar7")
rng = np.random.default_rng(0)
n = 10_000
q = rng.uniform(-1, 1, (n, model.nq))
v = rng.uniform(-2, 2, (n, model.nv))
a = rng.uniform(-5, 5, (n, model.nv))
tau = model.rnea(q, v, a)  # (frames, nv) [N m]
best = float("inf")
for _ in range(5):
    t0 = time.perf_counter()
    model.rnea(q, v, a)
    best = min(best, time.perf_counter() - t0)
print(f"{model!r}: rnea over {n} frames in {1e3 * best:.2f} ms (best of 5), "
      f"peak |tau| {np.abs(tau).max():.1f} N m")
# Forward dynamics undoes it.
print(f"  aba(rnea(a)) - a: max {np.abs(model.aba(q, v, tau) - a).max():.1e} rad/s^2")

# 2. An ANFIS surrogate of a pendulum's torque from its angle and velocity.
t = np.linspace(0, 1, 200)
angle, velocity = np.sin(2 * np.pi * t), 2 * np.pi * np.cos(2 * np.pi * t)
torque = 0.5 * velocity + 2.943 * np.sin(angle)
anfis = exodyn.anfis_fit(np.c_[angle, velocity], torque, ["angle", "velocity"], "torque",
                         mfs=[2], epochs=30)
print(f"ANFIS: {anfis.n_rules} rules, training RMSE {anfis.train_rmse:.2e} N m")

# 3. The seed 003 leg mechanism over one crank turn.
leg = exodyn.linkage_solve(preset="seed003-leg", steps=72)
print(f"linkage {leg['mechanism']}: {len(leg['crank_angle'])} crank positions, "
      f"{len(leg['points'])} points, {len(leg['angles'])} angles")

# 4. A C3D walk, read and analysed (events, angles, moments, powers, cycles).
if len(sys.argv) == 4:
    trial = exodyn.read_c3d(sys.argv[1])
    print(trial)
    result = exodyn.analyze(trial, mass=float(sys.argv[2]), height=float(sys.argv[3]))
    st = {r["quantity"]: r["mean"] for r in result["summary"]["spatiotemporal"]
          if r["side"] == "Both"}
    print(f"  kinematics {result['kinematics']}, kinetics {result['kinetics']}; "
          f"tables {sorted(result['tables'])}; {len(result['cycles'])} cycle curves")
    for k, val in list(st.items())[:4]:
        print(f"  {k}: {val:.3f}")
    for m in result["messages"]:
        print(f"  note: {m}")
