#!/usr/bin/env python3
"""The QP solver from Python, OSQP's way (docs/python.md "Tutorial 4").

Notebook-style: a small QP from scipy matrices, then the quadruped MPC's QP of the shared
problems (QUADMPC0) solved cold and QUADMPC1 warm after an update of q, l, u — the control loop's
pattern — and an infeasible problem whose certificate is returned as data.

Run from the checkout's root after `make build`:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/qp_interface.py [--shared ../shared]
"""
import argparse
import pathlib

import numpy as np
import scipy.sparse as sp

import pinnpc

ap = argparse.ArgumentParser()
ap.add_argument("--shared", default="../shared", help="the shared/ folder with qp-problems/")
args = ap.parse_args()

# %% 1. A small QP: minimize ½xᵀPx + qᵀx s.t. l ≤ Ax ≤ u (P: its upper triangle or the full matrix)
P = sp.csc_matrix([[4.0, 1.0], [0.0, 2.0]])
q = np.array([1.0, 1.0])
A = sp.csc_matrix([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
l, u = np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.7, 0.7])
res = pinnpc.qp.solve(P, q, A, l, u, eps_abs=1e-8, eps_rel=1e-8, polish=True)
print(f"small QP: {res.status} in {res.iter} iterations, x = {res.x}, y = {res.y}, objective {res.obj_val:.6f}")

# %% 2. The MPC's QP: set up once, solve; a new initial state changes q, l, u; solve warm
mpc = pathlib.Path(args.shared) / "qp-problems" / "mpc"
d0, d1 = pinnpc.qp.read_qps(mpc / "QUADMPC0.QPS"), pinnpc.qp.read_qps(mpc / "QUADMPC1.QPS")
prob = pinnpc.qp.Problem()
prob.setup(d0["P"], d0["q"], d0["A"], d0["l"], d0["u"])            # OSQP's defaults (eps 1e-3)
r0 = prob.solve()
print(f"QUADMPC0 cold: {r0.status} in {r0.iter} iterations, objective {r0.obj_val + d0['objective_constant']:.5f}, "
      f"setup {r0.setup_ms:.3f} ms + solve {r0.solve_ms:.3f} ms")
prob.update(q=d1["q"], l=d1["l"], u=d1["u"])
r1 = prob.solve()
print(f"QUADMPC1 warm: {r1.status} in {r1.iter} iterations, objective {r1.obj_val + d1['objective_constant']:.5f}, "
      f"solve {r1.solve_ms:.3f} ms")

# %% 3. Infeasibility is a status, with its certificate δy (Aᵀδy = 0, uᵀδy₊ + lᵀδy₋ < 0)
A_bad = sp.csc_matrix([[1.0, 1.0], [1.0, 1.0]])
bad = pinnpc.qp.solve(sp.csc_matrix((2, 2)), [0.0, 0.0], A_bad, [0.0, 2.0], [1.0, 3.0])
print(f"x1 + x2 in [0, 1] and in [2, 3]: {bad.status}, certificate {bad.prim_inf_cert}")
