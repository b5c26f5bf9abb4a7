"""The QP solver (src/qp, OSQP's ADMM algorithm) with OSQP's Python interface.

    minimize ½xᵀPx + qᵀx  subject to  l ≤ Ax ≤ u

    res = pinnpc.qp.solve(P, q, A, l, u, eps_abs=1e-6, polish=True)   # one problem
    prob = pinnpc.qp.Problem(); prob.setup(P, q, A, l, u, **settings)  # parametric use
    res = prob.solve(); prob.update(q=q1, l=l1, u=u1); res = prob.solve()   # warm from the last

P: scipy.sparse (n×n), its upper triangle or the full symmetric matrix; A: scipy.sparse (m×n);
q, l, u: array-likes, ±inf (or |b| ≥ 1e30) for absent bounds. Settings: the fields of
qp::Settings (src/qp/settings.hpp, docs/qp.md) as keywords. The result has OSQP's names: x, y,
obj_val, status (a string: solved, primal_infeasible, …), iter, and the rest of qp::Result
(z, prim_res, dual_res, duality_gap, rho, polished, setup_ms, solve_ms, …); ``info`` is the
result itself (OSQP's ``res.info.obj_val`` works). The solver is the C++ one: the same data and
settings give the same iterates, bit for bit, as from C++ (``pinnpc qp solve``).
"""
import numpy as _np
import scipy.sparse as _sp

from . import _pinnpc
from ._pinnpc import InputError

_c = _pinnpc.qp
Settings = _c.Settings
Result = _c.Result
Result.info = property(lambda self: self)

#: The settings solve() and Problem.setup() take as keywords, with their defaults.
SETTINGS = {name: getattr(Settings(), name) for name in dir(Settings()) if not name.startswith("_")
            and name != "validate"}


def settings(**kwargs):
    """A qp::Settings with the given fields (validated: InputError "qp settings: FIELD: …")."""
    s = Settings()
    for key, value in kwargs.items():
        if key not in SETTINGS:
            raise InputError(f"qp settings: {key}: expected one of {', '.join(sorted(SETTINGS))}, got '{key}'")
        setattr(s, key, type(SETTINGS[key])(value))
    s.validate()
    return s


def _csc(M):
    """M as scipy.sparse CSC float64 (a dense array-like is converted)."""
    if not _sp.issparse(M):
        M = _sp.csc_matrix(_np.asarray(M, dtype=float))
    M = M.tocsc()
    if M.dtype != _np.float64:
        M = M.astype(_np.float64)
    return M


def _vec(v):
    """v as a contiguous float64 vector."""
    return _np.ascontiguousarray(v, dtype=_np.float64).reshape(-1)


class Problem:
    """A QP set up once, then updated and solved (qp::Solver)."""

    def __init__(self):
        self._solver = _c.Solver()
        self._P = self._A = None

    def setup(self, P, q, A, l, u, **kwargs):
        """Sets up the problem (scaling, ordering, factorization). Settings as keywords."""
        self._P, self._A = _csc(P), _csc(A)
        self._l, self._u = _vec(l), _vec(u)
        self._solver.setup(self._P, _vec(q), self._A, self._l, self._u, settings(**kwargs))

    def solve(self):
        """Runs ADMM (from the last iterates when warm_start, the default). Returns a Result."""
        return self._solver.solve()

    def update(self, q=None, l=None, u=None, Px=None, Ax=None, P=None, A=None):
        """New data, same dimensions and sparsity pattern: q, l and u (l and u together, or one
        of them with the other kept), the values of P and A — as OSQP's Px and Ax (the nonzeros in
        the CSC order of the matrices given to setup) or as matrices P, A of that pattern."""
        if q is not None:
            self._solver.update_q(_vec(q))
        if l is not None or u is not None:
            lo = _vec(l) if l is not None else self._l
            hi = _vec(u) if u is not None else self._u
            self._solver.update_bounds(lo, hi)
            self._l, self._u = lo, hi
        newP = self._with_values(self._P, Px, P)
        newA = self._with_values(self._A, Ax, A)
        if newP is not None and newA is not None:
            self._solver.update_P_A_values(newP, newA)
        elif newP is not None:
            self._solver.update_P_values(newP)
        elif newA is not None:
            self._solver.update_A_values(newA)
        if newP is not None:
            self._P = newP
        if newA is not None:
            self._A = newA

    @staticmethod
    def _with_values(M0, values, M):
        if values is None and M is None:
            return None
        if M is not None:
            return _csc(M)
        values = _vec(values)
        if values.size != M0.nnz:
            raise ValueError(f"update: expected {M0.nnz} values (the nonzeros of setup), got {values.size}")
        return _sp.csc_matrix((values, M0.indices, M0.indptr), shape=M0.shape)

    def warm_start(self, x=None, y=None):
        """Starts the next solve from x (n) and y (m) (zero for the one not given)."""
        n, m = self._solver.n, self._solver.m
        self._solver.warm_start(_vec(x) if x is not None else _np.zeros(n),
                                _vec(y) if y is not None else _np.zeros(m))

    def cold_start(self):
        """The next solve starts from zero."""
        self._solver.cold_start()

    def update_settings(self, **kwargs):
        """Changes settings that keep the factorization (tolerances, limits, polish, warm_start;
        qp::Solver::update_settings): the current ones with these replaced, validated."""
        current = self._solver.settings
        merged = {name: getattr(current, name) for name in SETTINGS}
        merged.update(kwargs)
        self._solver.update_settings(settings(**merged))

    @property
    def n(self):
        return self._solver.n

    @property
    def m(self):
        return self._solver.m


def solve(P, q, A, l, u, **kwargs):
    """Sets up and solves one QP (a new Problem each call). Returns a Result."""
    prob = Problem()
    prob.setup(P, q, A, l, u, **kwargs)
    return prob.solve()


def read_qps(path):
    """A QPS file (Maros–Mészáros format) in the solver's form: dict of P, A (scipy.sparse CSC),
    q, l, u (numpy), objective_constant (add it to obj_val) and name."""
    return _c.read_qps(str(path))
