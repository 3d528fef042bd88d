"""Reference statistics of the full quadratic response surfaces of seed 003 (Tables A1/A2),
computed independently of exodyn with numpy (normal equations via numpy.linalg.inv, hat matrix
H = X (X'X)^-1 X', PRESS as the explicit leave-one-out sum of 45 refits with numpy.linalg.lstsq).

Run once from the repository root:
    /work/venv/bin/python crates/surrogate/tests/data/make_seed003_stats.py
It writes crates/surrogate/tests/data/seed003_quadratic_stats.json.
"""
import csv, json, itertools
import numpy as np

rows = list(csv.DictReader(open("examples/seed003/design_points.csv")))
inputs = ["P1", "P5", "P6", "P10", "P11", "P12"]
X = np.array([[float(r[c]) for c in inputs] for r in rows])
lo, hi = X.min(0), X.max(0)
Z = (X - (lo + hi) / 2) / ((hi - lo) / 2)
k = len(inputs)
cols = [np.ones(len(Z))] + [Z[:, i] for i in range(k)]
cols += [Z[:, i] * Z[:, j] for i, j in itertools.combinations(range(k), 2)]
cols += [Z[:, i] ** 2 for i in range(k)]
F = np.array(cols).T
n, p = F.shape
out = {}
for name in ["P7", "P8", "P9"]:
    y = np.array([float(r[name]) for r in rows])
    C = np.linalg.inv(F.T @ F)
    beta = C @ F.T @ y
    e = y - F @ beta
    sse, sst = e @ e, ((y - y.mean()) ** 2).sum()
    press = 0.0
    for i in range(n):
        m = np.arange(n) != i
        b, *_ = np.linalg.lstsq(F[m], y[m], rcond=None)
        press += (y[i] - F[i] @ b) ** 2
    s2 = sse / (n - p)
    out[name] = {
        "r2": 1 - sse / sst,
        "r2_adjusted": 1 - s2 / (sst / (n - 1)),
        "r2_predicted": 1 - press / sst,
        "press": press,
        "rmse": float(np.sqrt(sse / n)),
        "sigma": float(np.sqrt(s2)),
        "f": ((sst - sse) / (p - 1)) / s2,
        "coefficients": beta.tolist(),
        "std_errors": np.sqrt(s2 * np.diag(C)).tolist(),
    }
json.dump(out, open("crates/surrogate/tests/data/seed003_quadratic_stats.json", "w"), indent=1)
