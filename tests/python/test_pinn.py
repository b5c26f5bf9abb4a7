"""pinnpc.pinn: the shipped model's predictions and Jacobians (batched = one by one, Jacobians =
finite differences); a network trained in PyTorch, exported, loaded, predicts what it predicts in
PyTorch to 1e-6 (direct and residual form); the layout is checked before anything is written;
the shipped network exported through PyTorch drives opi-pinnpc to the same log, bit for bit."""
import numpy as np
import pytest
import torch
import yaml

import pinnpc
from conftest import DATA

SHIPPED = "models/pinn/kirin-default.h5"


def points(n, seed=0):
    """n plausible trot points: state, forces, feet, T, payload (seeded)."""
    rng = np.random.default_rng(seed)
    x0 = np.zeros((n, 12))
    x0[:, :3] = rng.uniform(-1, 1, (n, 3)) + [0, 0, 0.38]
    x0[:, 3:6] = rng.uniform(-0.1, 0.1, (n, 3)) + [0, -0.05, 0]
    x0[:, 5] = rng.uniform(-np.pi, np.pi, n)
    x0[:, 6:] = rng.uniform(-0.3, 0.3, (n, 6))
    u = np.tile([0, 0, 180.0], (n, 4)) + rng.uniform(-20, 20, (n, 12))
    feet = np.array([[0.4, 0.25, -0.38], [0.4, -0.25, -0.38], [-0.4, 0.25, -0.38], [-0.4, -0.25, -0.38]])
    r_c = feet.reshape(1, 12) + rng.uniform(-0.03, 0.03, (n, 12))
    T = rng.uniform(0.005, 0.03, n)
    w = np.column_stack([rng.uniform(25, 100, n), rng.uniform(-2, 2, (n, 3))])
    return x0, u, r_c, T, w


def torch_prediction(net, norm, x0, u, r_c, T, w, dtype):
    """The direct-form prediction of docs/model.md written in PyTorch, from the C++ features:
    x(T) = x₀ + Q(ψ₀) T (μ_out + σ_out ⊙ N((φ − μ_in) / σ_in)), Q = blockdiag(Rz, I, Rz, Rz)."""
    phi = torch.tensor(pinnpc.pinn.features(x0, u, r_c, T, w), dtype=dtype)
    z = (phi - torch.tensor(norm["input_mean"], dtype=dtype)) / torch.tensor(norm["input_std"], dtype=dtype)
    with torch.no_grad():
        rate = torch.tensor(norm["output_mean"], dtype=dtype) + torch.tensor(norm["output_std"], dtype=dtype) * net(z)
    delta = rate.double().numpy() * T[:, None]
    c, s = np.cos(x0[:, 5]), np.sin(x0[:, 5])
    out = x0.copy()
    for blk in (0, 6, 9):
        dx, dy = delta[:, blk], delta[:, blk + 1]
        out[:, blk] += c * dx - s * dy
        out[:, blk + 1] += s * dx + c * dy
        out[:, blk + 2] += delta[:, blk + 2]
    out[:, 3:6] += delta[:, 3:6]
    return out


def user_network(seed=1, width=48):
    torch.manual_seed(seed)
    return torch.nn.Sequential(torch.nn.Linear(37, width), torch.nn.Tanh(), torch.nn.Linear(width, width),
                               torch.nn.Tanh(), torch.nn.Linear(width, 12))


def user_normalization(seed=2):
    rng = np.random.default_rng(seed)
    return {"input_mean": rng.normal(0, 1, 37), "input_std": rng.uniform(0.5, 2, 37),
            "output_mean": rng.normal(0, 0.1, 12), "output_std": rng.uniform(0.1, 3, 12)}


def test_shipped_model_batched_equals_one_by_one_and_jacobians_are_derivatives():
    model = pinnpc.pinn.load(SHIPPED)
    x0, u, r_c, T, w = points(16)
    x = model.predict(x0, u, r_c, T, w)
    xj, A, B = model.predict_jacobians(x0, u, r_c, T, w)
    assert x.shape == (16, 12) and A.shape == B.shape == (16, 12, 12)
    np.testing.assert_allclose(x, xj, rtol=0, atol=1e-12)  # two code paths: equal to rounding
    for i in range(16):
        assert np.array_equal(model.predict(x0[i], u[i], r_c[i], T[i], w[i]), x[i])
    h = 1e-6
    for i in range(4):
        for j in range(12):
            e = np.zeros(12)
            e[j] = h
            dA = (model.predict(x0[i] + e, u[i], r_c[i], T[i], w[i]) - model.predict(x0[i] - e, u[i], r_c[i], T[i], w[i])) / (2 * h)
            dB = (model.predict(x0[i], u[i] + e, r_c[i], T[i], w[i]) - model.predict(x0[i], u[i] - e, r_c[i], T[i], w[i])) / (2 * h)
            np.testing.assert_allclose(A[i][:, j], dA, atol=1e-6)
            np.testing.assert_allclose(B[i][:, j], dB, atol=1e-8)


def test_torch_network_exported_predicts_as_in_torch(tmp_path):
    net, norm = user_network(), user_normalization()
    model = pinnpc.pinn.export_torch(net, tmp_path / "mine.h5", norm, t_max=0.03)
    assert model.form == "direct" and model.hidden_layers == 2 and model.hidden_width == 48
    x0, u, r_c, T, w = points(200, seed=5)
    x = model.predict(x0, u, r_c, T, w)
    assert np.max(np.abs(x - torch_prediction(net, norm, x0, u, r_c, T, w, torch.float32))) <= 1e-6
    assert np.max(np.abs(x - torch_prediction(net.double(), norm, x0, u, r_c, T, w, torch.float64))) <= 1e-12
    back = pinnpc.pinn.read_model_file(tmp_path / "mine.h5")
    assert back["activation"] == "tanh" and np.array_equal(back["input_std"], norm["input_std"])


def test_residual_export_keeps_the_base_physics(tmp_path):
    """A residual model of the shipped file's SRB: the network's term is x − (the same model with
    a zero network), and that is the PyTorch network's Q T rate to 1e-6."""
    net, norm = user_network(seed=3), user_normalization(seed=4)
    zero = user_network(seed=3)
    with torch.no_grad():
        zero[-1].weight.zero_()
        zero[-1].bias.zero_()
    zero_norm = dict(norm, output_mean=np.zeros(12))
    base = pinnpc.pinn.read_model_file(SHIPPED)
    kw = dict(t_max=0.03, base=SHIPPED, contact_inputs=False, force_inputs=True)
    mine = pinnpc.pinn.export_torch(net, tmp_path / "res.h5", norm, **kw)
    srb = pinnpc.pinn.export_torch(zero, tmp_path / "zero.h5", zero_norm, **kw)
    assert mine.form == base["form"] == "residual"
    x0, u, r_c, T, w = points(100, seed=6)
    term = mine.predict(x0, u, r_c, T, w) - srb.predict(x0, u, r_c, T, w)
    ref = torch_prediction(net, norm, x0, u, r_c, T, w, torch.float32) - x0
    assert np.max(np.abs(term - ref)) <= 1e-6


def test_layout_is_checked_before_writing(tmp_path):
    norm = user_normalization()
    bad_width = torch.nn.Sequential(torch.nn.Linear(36, 8), torch.nn.ReLU(), torch.nn.Linear(8, 12))
    with pytest.raises(pinnpc.InputError, match=r"network/W0: expected 8×37, got 8×36"):
        pinnpc.pinn.export_torch(bad_width, tmp_path / "a.h5", norm, t_max=0.03)
    dropout = torch.nn.Sequential(torch.nn.Linear(37, 8), torch.nn.Dropout(), torch.nn.Linear(8, 12))
    with pytest.raises(pinnpc.InputError, match=r"^net: layer 1: expected ReLU, Tanh or SiLU, got Dropout"):
        pinnpc.pinn.export_torch(dropout, tmp_path / "b.h5", norm, t_max=0.03)
    mixed = torch.nn.Sequential(torch.nn.Linear(37, 8), torch.nn.ReLU(), torch.nn.Linear(8, 8), torch.nn.Tanh(),
                                torch.nn.Linear(8, 12))
    with pytest.raises(pinnpc.InputError, match=r"one activation throughout"):
        pinnpc.pinn.export_torch(mixed, tmp_path / "c.h5", norm, t_max=0.03)
    with pytest.raises(pinnpc.InputError, match=r"normalization/input_std"):
        pinnpc.pinn.export_torch(user_network(), tmp_path / "d.h5", dict(norm, input_std=np.zeros(37)), t_max=0.03)
    assert list(tmp_path.iterdir()) == []


def shipped_as_torch():
    """The shipped model's network as a PyTorch MLP (float64: its weights exactly)."""
    f = pinnpc.pinn.read_model_file(SHIPPED)
    act = {"relu": torch.nn.ReLU, "tanh": torch.nn.Tanh, "silu": torch.nn.SiLU}[f["activation"]]
    mods = []
    for k, (W, b) in enumerate(f["layers"]):
        lin = torch.nn.Linear(W.shape[1], W.shape[0]).double()
        with torch.no_grad():
            lin.weight.copy_(torch.from_numpy(W))
            lin.bias.copy_(torch.from_numpy(b))
        mods += [lin] + ([act()] if k + 1 < len(f["layers"]) else [])
    norm = {k: f[k] for k in ("input_mean", "input_std", "output_mean", "output_std", "data_scale")}
    return torch.nn.Sequential(*mods), norm, f


def test_shipped_network_through_torch_drives_opi_pinnpc_identically(tmp_path):
    net, norm, f = shipped_as_torch()
    pinnpc.pinn.export_torch(net, tmp_path / "again.h5", norm, t_max=f["t_max"], t_min=f["t_min"], base=SHIPPED)
    d = yaml.safe_load((DATA / "opi-pinnpc-short.yaml").read_text())
    a = pinnpc.run(d, log_rate=1000)
    d["controller"]["model"] = str(tmp_path / "again.h5")
    b = pinnpc.run(d, log_rate=1000)
    cols = [i for i, c in enumerate(pinnpc.log_columns) if c not in pinnpc.timing_columns]
    assert not a.fell and a.metrics["tracked_samples"] > 0
    assert np.array_equal(a.log_array[:, cols], b.log_array[:, cols])
