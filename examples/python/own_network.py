#!/usr/bin/env python3
"""Your own network in opi-pinnpc, without C++ (docs/python.md "Tutorial 3").

Notebook-style: each block is a cell. It generates a small dataset with the CLI, trains an MLP in
PyTorch on the residual of the shipped trot model's rigid-body step, exports it into a model file
(the layout checked), checks that the C++ kernel predicts what PyTorch predicts, and trots
under opi-pinnpc with it, beside that shipped PINN (models/pinn/kirin-trot.h5) and the rigid-body NMPC.

Run from the checkout's root after `make build`:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/own_network.py [--out DIR] [--epochs N]
"""
import argparse
import pathlib
import subprocess
import tempfile

import numpy as np
import torch

import pinnpc
from pinnpc import _paths

ap = argparse.ArgumentParser()
ap.add_argument("--out", default=None, help="folder for the dataset and the model (default: a temporary one)")
ap.add_argument("--epochs", type=int, default=400)
ap.add_argument("--duration", type=float, default=9.0, help="s of the opi-pinnpc runs (OPI ≤ 3 s, then the trot)")
args = ap.parse_args()
out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="own-network-"))
out.mkdir(parents=True, exist_ok=True)
BASE = "models/pinn/kirin-trot.h5"         # a shipped model of this layout (forces in, no stance flags): its SRB physics, payload model, ranges

# %% 1. Data: 12 short trots under random payloads (configs/datagen/quick.yaml, 3 s here)
data = out / "quick.h5"
if not data.exists():
    subprocess.run([_paths.CLI, "datagen", "--config", "configs/datagen/quick.yaml", "--out", data], check=True)
pairs = pinnpc.pinn.read_pairs(data, window_samples=[3])     # T = 0.03 s: the NMPC's step
x0, u, r_c, T, w, xT, r_p = (pairs[k] for k in ("x0", "u", "r_c", "T", "w", "xT", "r_p_B"))
print(f"{len(T)} training pairs of T = {T[0]} s")

# %% 2. The rigid-body term of the residual form: the base model with a zero network predicts it
base = pinnpc.pinn.read_model_file(BASE)
zero_net = torch.nn.Sequential(torch.nn.Linear(37, 8), torch.nn.ReLU(), torch.nn.Linear(8, 12))
for p in zero_net.parameters():
    torch.nn.init.zeros_(p)
zero_norm = {"input_mean": base["input_mean"], "input_std": base["input_std"], "output_mean": np.zeros(12),
             "output_std": base["output_std"]}
srb = pinnpc.pinn.export_torch(zero_net, out / "srb-only.h5", zero_norm, t_max=0.03, t_min=0.03, base=BASE)
x_srb = srb.predict(x0, u, r_c, T, w, r_p_B=r_p)

# %% 3. Features and labels: the network's term is Q(ψ₀) T rate (docs/model.md); the label is the
# rate that closes the gap to the recorded state, in the heading frame of x₀.
phi = pinnpc.pinn.features(x0, u, r_c, T, w)
gap = xT - x_srb
gap[:, 3:6] = (gap[:, 3:6] + np.pi) % (2 * np.pi) - np.pi
c, s = np.cos(x0[:, 5]), np.sin(x0[:, 5])
rate = gap / T[:, None]
for blk in (0, 6, 9):                         # Rz(ψ₀)ᵀ on p, v, ω
    gx, gy = rate[:, blk].copy(), rate[:, blk + 1].copy()
    rate[:, blk], rate[:, blk + 1] = c * gx + s * gy, -s * gx + c * gy
norm = {"input_mean": phi.mean(0), "input_std": phi.std(0) + 1e-6,
        "output_mean": rate.mean(0), "output_std": rate.std(0) + 1e-6}

# %% 4. Train in PyTorch (yours: any MLP of Linear + ReLU/Tanh/SiLU layers)
torch.manual_seed(0)
net = torch.nn.Sequential(torch.nn.Linear(37, 64), torch.nn.ReLU(), torch.nn.Linear(64, 64), torch.nn.ReLU(),
                          torch.nn.Linear(64, 12))
z = torch.tensor((phi - norm["input_mean"]) / norm["input_std"], dtype=torch.float32)
y = torch.tensor((rate - norm["output_mean"]) / norm["output_std"], dtype=torch.float32)
rng = np.random.default_rng(0)
val = rng.random(len(z)) < 0.1   # random pairs (docs/pinn.md splits by payload, which a real study should)
opt = torch.optim.Adam(net.parameters(), lr=1e-3)
for epoch in range(args.epochs):
    opt.zero_grad()
    loss = torch.mean((net(z[~val]) - y[~val]) ** 2)
    loss.backward()
    opt.step()
with torch.no_grad():
    val_loss = torch.mean((net(z[val]) - y[val]) ** 2).item()
print(f"trained {args.epochs} epochs: train loss {loss.item():.4f}, validation {val_loss:.4f} (normalized; 1 = the mean)")

# %% 5. Export into the model file opi-pinnpc loads (the base's physics and options kept)
mine = pinnpc.pinn.export_torch(net, out / "mine.h5", norm, t_max=0.03, t_min=0.03, base=BASE,
                                data_source=str(data), training_config=f"examples/python/own_network.py, "
                                f"{args.epochs} epochs Adam 1e-3, 37-64-64-12 ReLU")
with torch.no_grad():
    rate_torch = norm["output_mean"] + norm["output_std"] * net(z).double().numpy()
term = mine.predict(x0, u, r_c, T, w, r_p_B=r_p) - x_srb
term_torch = np.empty_like(rate_torch)
for blk in (0, 6, 9):
    term_torch[:, blk] = c * rate_torch[:, blk] - s * rate_torch[:, blk + 1]
    term_torch[:, blk + 1] = s * rate_torch[:, blk] + c * rate_torch[:, blk + 1]
    term_torch[:, blk + 2] = rate_torch[:, blk + 2]
term_torch[:, 3:6] = rate_torch[:, 3:6]
print(f"C++ kernel vs PyTorch: max |Δx| = {np.max(np.abs(term - term_torch * T[:, None])):.2e}")

# %% 6. Trot under opi-pinnpc with it: 50 kg at (0.05, 0) m, unknown to the controller
scenario = {"robot": "models/kirin/kirin.xml", "duration": args.duration, "seed": 1,
            "payload": {"mass": 50.0, "com_offset": [0.05, 0.0, 0.0]},
            "identification": {"enabled": True, "max_time": 3.0},
            "reference": {"speed": 0.2, "height": 0.38, "pitch": -0.05, "yaw": 2.95}}
for label, controller in [("your network", {"name": "opi-pinnpc", "predictor": "pinn", "model": str(out / "mine.h5")}),
                          ("trot PINN   ", {"name": "opi-pinnpc", "predictor": "pinn", "model": BASE}),
                          ("rigid body", {"name": "opi-pinnpc", "predictor": "srb-rk4"})]:
    r = pinnpc.run(dict(scenario, controller=controller))
    print(f"opi-pinnpc, {label:12s}: fell {r.fell}, position RMSE {r.metrics['rmse_position_m'] * 1e3:.2f} mm, "
          f"orientation {r.metrics['rmse_orientation_rad'] * 1e3:.2f} mrad, MPC median {r.metrics['mpc_ms']['median']:.3f} ms")
    if label == "your network":
        assert not r.fell, "the robot fell with the exported network"
print(f"files in {out}")
