"""pinnpc.qp: the QP from Python equals the C++ solver's result (`pinnpc qp solve`, its
metrics.json) on the shared problems — status, iterations, objective, residuals and gap, bit for
bit — cold and warm; scipy inputs in any sparse format give the same bits; infeasibility is a
status; bad input raises."""
import json

import numpy as np
import pytest
import scipy.sparse as sp

import pinnpc
from conftest import run_cli

EXACT = ("iterations", "prim_res", "dual_res", "duality_gap", "rho_updates")


def cli_solve(tmp_path, file, *flags):
    out = tmp_path / file.stem
    run_cli("qp", "solve", file, "--out", out, *flags)
    return json.loads((out / "metrics.json").read_text())


def assert_same(res, d, cli):
    assert res.status == cli["status"]
    assert res.obj_val + d["objective_constant"] == cli["objective"]
    for key, value in zip(EXACT, (res.iter, res.prim_res, res.dual_res, res.duality_gap, res.rho_updates)):
        assert value == cli[key], key


def problems(shared):
    return sorted((shared / "maros-meszaros").glob("*.QPS")) + sorted((shared / "mpc").glob("*.QPS"))


@pytest.mark.parametrize("flags", [(), ("--polish", "--eps-abs", "1e-6", "--eps-rel", "1e-6", "--max-iter", "200000")])
def test_every_shared_problem_equals_the_cli(shared, tmp_path, flags):
    settings = {}
    if flags:
        settings = dict(polish=True, eps_abs=1e-6, eps_rel=1e-6, max_iter=200000)
    files = problems(shared)
    assert len(files) >= 10
    for file in files:
        d = pinnpc.qp.read_qps(file)
        res = pinnpc.qp.solve(d["P"], d["q"], d["A"], d["l"], d["u"], **settings)
        assert_same(res, d, cli_solve(tmp_path, file, *flags))


def test_scipy_formats_give_the_same_bits(shared):
    d = pinnpc.qp.read_qps(shared / "mpc" / "QUADMPC0.QPS")
    ref = pinnpc.qp.solve(d["P"], d["q"], d["A"], d["l"], d["u"])
    P_upper = sp.triu(d["P"]).tocoo()          # OSQP's convention: the upper triangle
    A_csr = d["A"].tocsr()
    res = pinnpc.qp.solve(P_upper, list(d["q"]), A_csr, d["l"], d["u"])
    assert res.iter == ref.iter and res.status == "solved"
    assert np.array_equal(res.x, ref.x) and np.array_equal(res.y, ref.y)
    assert res.obj_val == ref.obj_val and res.info.obj_val == ref.obj_val


def test_warm_start_after_an_update_equals_the_cli(shared, tmp_path):
    d0 = pinnpc.qp.read_qps(shared / "mpc" / "QUADMPC0.QPS")
    d1 = pinnpc.qp.read_qps(shared / "mpc" / "QUADMPC1.QPS")
    prob = pinnpc.qp.Problem()
    prob.setup(d0["P"], d0["q"], d0["A"], d0["l"], d0["u"])
    r0 = prob.solve()
    prob.update(q=d1["q"], l=d1["l"], u=d1["u"])
    r1 = prob.solve()
    cli = cli_solve(tmp_path, shared / "mpc" / "QUADMPC1.QPS", "--warm-from", shared / "mpc" / "QUADMPC0.QPS")
    assert cli["warm_start"] and r1.iter < r0.iter
    assert_same(r1, d1, cli)
    # the same values through Px / Ax (OSQP's update) keep the solution
    prob.update(Px=d1["P"].tocsc().data, Ax=d1["A"].tocsc().data)
    r2 = prob.solve()
    assert r2.status == "solved" and abs(r2.obj_val - r1.obj_val) <= 1e-3 * abs(r1.obj_val)


def test_explicit_warm_start_from_the_solution_converges_at_the_first_check():
    P = sp.csc_matrix(np.array([[4.0, 1.0], [1.0, 2.0]]))
    A = sp.csc_matrix(np.array([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]))
    q, l, u = np.array([1.0, 1.0]), np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.7, 0.7])
    prob = pinnpc.qp.Problem()
    prob.setup(P, q, A, l, u, eps_abs=1e-9, eps_rel=1e-9, polish=True)
    res = prob.solve()
    assert res.status == "solved"
    np.testing.assert_allclose(res.x, [0.3, 0.7], atol=1e-8)   # OSQP's documented demo problem
    assert res.obj_val == pytest.approx(1.88, abs=1e-8)
    prob.warm_start(x=res.x, y=res.y)
    assert prob.solve().iter <= 25
    prob.update_settings(max_iter=10, polish=False)
    prob.cold_start()
    capped = prob.solve()
    assert capped.status == "max_iterations" and capped.iter == 10


def test_infeasibility_is_a_status_with_a_certificate():
    P = sp.csc_matrix((2, 2))
    A = sp.csc_matrix(np.array([[1.0, 1.0], [1.0, 1.0]]))
    res = pinnpc.qp.solve(P, [0.0, 0.0], A, [0.0, 2.0], [1.0, 3.0])
    assert res.status == "primal_infeasible"
    c = res.prim_inf_cert
    assert np.max(np.abs(c)) == pytest.approx(1.0)
    assert np.linalg.norm(A.T @ c, np.inf) < 1e-4            # Aᵀδy ≈ 0 …
    assert np.array([1.0, 3.0]) @ np.maximum(c, 0) + np.array([0.0, 2.0]) @ np.minimum(c, 0) < 0   # … uᵀδy₊ + lᵀδy₋ < 0


def test_bad_input_raises():
    P, A = sp.eye(2, format="csc"), sp.eye(2, format="csc")
    with pytest.raises(pinnpc.InputError, match="^qp settings: eps_abs: expected a finite number"):
        pinnpc.qp.solve(P, [0, 0], A, [0, 0], [1, 1], eps_abs=-1.0)
    with pytest.raises(pinnpc.InputError, match="^qp settings: colour: expected one of"):
        pinnpc.qp.solve(P, [0, 0], A, [0, 0], [1, 1], colour=1)
    with pytest.raises(pinnpc.InputError):
        pinnpc.qp.solve(P, [0, 0, 0], A, [0, 0], [1, 1])
    with pytest.raises(pinnpc.InputError, match="QPS"):
        pinnpc.qp.read_qps("no-such-file.QPS")
    prob = pinnpc.qp.Problem()
    prob.setup(P, [0, 0], A, [0, 0], [1, 1])
    with pytest.raises(ValueError, match="dimension_mismatch"):
        prob.update(q=[1.0, 2.0, 3.0])
