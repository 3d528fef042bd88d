#!/usr/bin/env python3
"""Pinocchio reference for exodyn's reference chains `planar7` and `spatial21`.

Builds the chains exactly as `exodyn_model::samples::{planar7_spec, spatial21_spec}` do
(7 links, joint k+1 at (0.4, 0, 0) of link k, link k of mass k kg with centre of mass at
(0.2, 0, 0) and inertia diag(0.001 m, m l^2/12, m l^2/12) about it; planar7 joins links by
revolutes about z, spatial21 by revolutes about x, y, z through massless bodies; gravity
(0, -9.81, 0)) and

  * times pinocchio.rneaInParallel(1 thread) over N random states (ns per call), and
  * with --fixtures DIR writes tau = RNEA(q, v, a) and M = CRBA(q) for a few seeded states as
    CSV, the peer reference values of crates/dynamics/tests/pinocchio_peer.rs.

Run:  /work/venv/bin/python crates/dynamics/benches/pinocchio_reference.py [--n 4000] [--reps 50]
"""
import argparse
import json
import time

import numpy as np
import pinocchio as pin

L = 0.4


def link_inertia(m):
    return pin.Inertia(m, np.array([0.5 * L, 0.0, 0.0]),
                       np.diag([1e-3 * m, m * L * L / 12.0, m * L * L / 12.0]))


def build(kind):
    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, -9.81, 0.0]), np.zeros(3))
    parent = 0
    for k in range(1, 8):
        at = pin.SE3(np.eye(3), np.array([L if k > 1 else 0.0, 0.0, 0.0]))
        axes = ["RZ"] if kind == "planar7" else ["RX", "RY", "RZ"]
        for i, ax in enumerate(axes):
            joint = getattr(pin, "JointModel" + ax)()
            placement = at if i == 0 else pin.SE3.Identity()
            jid = model.addJoint(parent, joint, placement, f"j{k}{ax[-1].lower()}")
            last = i == len(axes) - 1
            inertia = link_inertia(float(k)) if last else pin.Inertia.Zero()
            model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
            parent = jid
    return model


def time_rnea(model, n, reps, seed=1):
    rng = np.random.default_rng(seed)
    Q = rng.uniform(-np.pi, np.pi, (model.nq, n))
    V = rng.uniform(-1, 1, (model.nv, n))
    A = rng.uniform(-1, 1, (model.nv, n))
    tau = np.zeros((model.nv, n))
    pool = pin.ModelPool(model, 1)
    pin.rneaInParallel(1, pool, Q, V, A, tau)  # warm-up
    best = []
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        pin.rneaInParallel(1, pool, Q, V, A, tau)
        best.append((time.perf_counter_ns() - t0) / n)
    return float(np.median(best)), float(np.min(best))


def fixtures(model, name, out):
    rng = np.random.default_rng(7)
    data = model.createData()
    rows = []
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, model.nq)
        v = rng.uniform(-1, 1, model.nv)
        a = rng.uniform(-1, 1, model.nv)
        tau = pin.rnea(model, data, q, v, a)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        rows.append(np.concatenate([q, v, a, tau, M.reshape(-1)]))
    n = model.nv
    header = ([f"q{i}" for i in range(n)] + [f"v{i}" for i in range(n)] + [f"a{i}" for i in range(n)]
              + [f"tau{i}" for i in range(n)] + [f"M{i}_{j}" for i in range(n) for j in range(n)])
    np.savetxt(f"{out}/pinocchio_{name}.csv", np.array(rows), delimiter=",", header=",".join(header),
               comments="", fmt="%.17g")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=4000)
    ap.add_argument("--reps", type=int, default=50)
    ap.add_argument("--fixtures")
    args = ap.parse_args()
    for name in ["planar7", "spatial21"]:
        model = build(name)
        if args.fixtures:
            fixtures(model, name, args.fixtures)
        med, best = time_rnea(model, args.n, args.reps)
        print(json.dumps({"peer": f"pinocchio {pin.__version__}", "model": name, "algorithm": "rnea",
                          "dofs": model.nv, "ns_per_call": round(med, 1), "ns_per_call_min": round(best, 1)}))


if __name__ == "__main__":
    main()
