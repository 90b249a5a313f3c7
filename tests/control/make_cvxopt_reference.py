#!/usr/bin/python3
"""Writes tests/control/data/cvxopt_reference.txt: random strictly convex QPs with a diagonal
Hessian, bounds and two-sided rows, solved by cvxopt (Debian python3-cvxopt), the reference the
QP tests compare with. Run with Debian's python3: /usr/bin/python3 make_cvxopt_reference.py

Format, one problem after another:
  n m
  h (n)  g (n)  lower (n)  upper (n)        one line each; 'inf' / '-inf' for no bound
  A (m lines of n)
  lower_A (m)  upper_A (m)
  x (n)                                      cvxopt's solution
"""
import os
import numpy as np
import cvxopt
from cvxopt import matrix, solvers

solvers.options.update({"show_progress": False, "abstol": 1e-9, "reltol": 1e-9, "feastol": 1e-9,
                        "maxiters": 200})
rng = np.random.default_rng(20261213)


def problem(n, m):
    h = 10.0 ** rng.uniform(-2, 1, n)
    g = rng.normal(0, 3, n)
    x_f = rng.normal(0, 1, n)
    A = rng.normal(0, 1, (m, n)) * (rng.uniform(size=(m, n)) < 0.7)
    v = A @ x_f
    lo = np.full(m, -np.inf)
    up = np.full(m, np.inf)
    for k in range(m):
        s = rng.uniform()
        if s < 0.3:
            lo[k] = v[k] - rng.uniform(0, 0.5)
        elif s < 0.6:
            up[k] = v[k] + rng.uniform(0, 0.5)
        else:
            lo[k] = v[k] - rng.uniform(0, 0.3)
            up[k] = v[k] + rng.uniform(0, 0.3)
    lb = x_f - rng.uniform(0, 1, n)
    ub = x_f + rng.uniform(0, 1, n)
    free = rng.uniform(size=n) < 0.2
    lb[free] = -np.inf
    ub[free] = np.inf
    return h, g, lb, ub, A, lo, up


def solve(h, g, lb, ub, A, lo, up):
    n = len(h)
    G, b = [], []
    for i in range(n):
        e = np.zeros(n)
        e[i] = 1
        if np.isfinite(ub[i]): G.append(e); b.append(ub[i])
        if np.isfinite(lb[i]): G.append(-e); b.append(-lb[i])
    for k in range(A.shape[0]):
        if np.isfinite(up[k]): G.append(A[k]); b.append(up[k])
        if np.isfinite(lo[k]): G.append(-A[k]); b.append(-lo[k])
    r = solvers.qp(matrix(np.diag(h)), matrix(g), matrix(np.array(G)), matrix(np.array(b)))
    if r["status"] != "optimal":
        return None
    return np.array(r["x"]).ravel()


def line(values):
    return " ".join("inf" if v == np.inf else "-inf" if v == -np.inf else repr(float(v)) for v in values)


out = []
written = skipped = 0
while written < 200:
    n = int(rng.integers(2, 22))
    m = int(rng.integers(1, 18))
    h, g, lb, ub, A, lo, up = problem(n, m)
    x = solve(h, g, lb, ub, A, lo, up)
    if x is None:  # cvxopt did not reach its tolerances: not a reference
        skipped += 1
        continue
    written += 1
    out.append(f"{n} {m}")
    out += [line(h), line(g), line(lb), line(ub)]
    out += [line(row) for row in A]
    out += [line(lo), line(up), line(x)]
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "cvxopt_reference.txt")
with open(path, "w") as f:
    f.write(f"# 200 QPs solved by cvxopt {cvxopt.__version__}; written by make_cvxopt_reference.py\n")
    f.write("\n".join(out) + "\n")
print("wrote", path, "skipped", skipped)
