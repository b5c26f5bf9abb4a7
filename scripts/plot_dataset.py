#!/usr/bin/python3
"""Coverage of a `pinnpc datagen` dataset (docs/data.md).

usage: scripts/plot_dataset.py DATASET.h5 OUT.png

One figure of six panels:
  (a) payload mass histogram (truth) with the identified masses' errors as text;
  (b) payload CoM offsets x, y (truth, torso frame) with the identified ones;
  (c) forward speed vs. base height over all samples (2-D histogram, log colour);
  (d) roll and pitch rates (omega_x, omega_y, world) over all samples (2-D histogram);
  (e) total vertical force over the robot's weight (measured and commanded, histogram);
  (f) horizontal force per stance foot over its normal force (measured), i.e. the friction
      usage |F_xy| / F_z (histogram).
Needs h5py, numpy and matplotlib (Debian: python3-h5py python3-matplotlib; run with
/usr/bin/python3). Prints a one-line summary of the dataset.
"""
import sys

ROBOT_MASS_KG = 50.0  # docs/robot.md
G = 9.81


def fail(msg):
    print(f"error: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        fail(f"needs h5py and numpy ({e.name} missing; Debian: python3-h5py)")
    try:
        f = h5py.File(path, "r")
    except OSError:
        fail(f"{path}: expected an HDF5 file (missing or unreadable)")
    fmt = f.attrs.get("format")
    if isinstance(fmt, bytes):
        fmt = fmt.decode()
    if fmt != "pinnpc-dataset":
        fail(f"{path}: /: expected format 'pinnpc-dataset', got {fmt!r}")
    if int(f.attrs["format_version"]) != 1:
        fail(f"{path}: /: expected format_version 1, got {int(f.attrs['format_version'])}")
    inst = []
    for name in sorted(f):
        g = f[name]
        inst.append({
            "mass": float(g.attrs["payload_mass_kg"]),
            "mass_est": float(g.attrs["mass_est_kg"]),
            "offset": np.asarray(g.attrs["payload_com_offset_m"]),
            "offset_est": np.asarray(g.attrs["offset_est_m"]),
            "x": g["x"][()],
            "yaw0": float(g.attrs["yaw0_rad"]),
            "u_cmd": g["u_cmd"][()],
            "F_meas": g["F_meas"][()],
            "stance": g["stance"][()],
        })
    if not inst:
        fail(f"{path}: expected at least one instance group, got none")
    return inst, np


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    path, out = sys.argv[1], sys.argv[2]
    inst, np = load(path)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("needs matplotlib (Debian: python3-matplotlib)")

    mass = np.array([i["mass"] for i in inst])
    mass_err = np.array([i["mass_est"] - i["mass"] for i in inst])
    off = np.array([i["offset"][:2] for i in inst])
    off_est = np.array([i["offset_est"][:2] for i in inst])
    # Forward speed: velocity along the instance's initial heading.
    speed = np.concatenate([i["x"][:, 6] * np.cos(i["yaw0"]) + i["x"][:, 7] * np.sin(i["yaw0"]) for i in inst])
    height = np.concatenate([i["x"][:, 2] for i in inst])
    wx = np.concatenate([i["x"][:, 9] for i in inst])
    wy = np.concatenate([i["x"][:, 10] for i in inst])
    weight = np.concatenate([np.full(len(i["x"]), (ROBOT_MASS_KG + i["mass"]) * G) for i in inst])
    fz_meas = np.concatenate([i["F_meas"][:, 2::3].sum(axis=1) for i in inst]) / weight
    fz_cmd = np.concatenate([i["u_cmd"][:, 2::3].sum(axis=1) for i in inst]) / weight
    ratios = []
    for i in inst:
        F = i["F_meas"].reshape(-1, 4, 3)
        st = i["stance"].astype(bool)
        fz = F[:, :, 2]
        ok = st & (fz > 20.0)
        ratios.append(np.hypot(F[:, :, 0], F[:, :, 1])[ok] / fz[ok])
    friction = np.concatenate(ratios)

    fig, ax = plt.subplots(2, 3, figsize=(15, 8.5))
    a = ax[0, 0]
    a.hist(mass, bins=15, range=(25, 100), color="tab:blue", edgecolor="white")
    a.set_xlabel("payload mass (kg)")
    a.set_ylabel("instances")
    a.set_title(f"(a) payloads: {len(inst)} instances")
    a.text(0.02, 0.97, f"identified − true: max |Δm| = {np.abs(mass_err).max():.3g} kg", transform=a.transAxes,
           va="top", fontsize=8)
    a = ax[0, 1]
    a.scatter(off[:, 0] * 100, off[:, 1] * 100, s=14, label="true")
    a.scatter(off_est[:, 0] * 100, off_est[:, 1] * 100, s=14, marker="x", label="identified")
    a.set_xlabel("CoM offset x (cm)")
    a.set_ylabel("CoM offset y (cm)")
    a.set_title("(b) payload CoM offsets (torso frame)")
    a.legend(fontsize=8)
    a.set_aspect("equal")
    a = ax[0, 2]
    h = a.hist2d(speed, height, bins=60, cmap="viridis", norm=matplotlib.colors.LogNorm())
    fig.colorbar(h[3], ax=a, label="samples")
    a.set_xlabel("forward speed (m/s)")
    a.set_ylabel("base height (m)")
    a.set_title("(c) speed × height coverage")
    a = ax[1, 0]
    h = a.hist2d(wx, wy, bins=60, cmap="viridis", norm=matplotlib.colors.LogNorm())
    fig.colorbar(h[3], ax=a, label="samples")
    a.set_xlabel("ω_x (rad/s)")
    a.set_ylabel("ω_y (rad/s)")
    a.set_title("(d) roll/pitch rate coverage")
    a = ax[1, 1]
    a.hist(fz_meas, bins=80, alpha=0.6, label="measured")
    a.hist(fz_cmd, bins=80, alpha=0.6, label="commanded")
    a.set_xlabel("Σ F_z / weight")
    a.set_ylabel("samples")
    a.set_title("(e) vertical force coverage")
    a.legend(fontsize=8)
    a = ax[1, 2]
    a.hist(friction, bins=80, color="tab:green")
    a.set_xlabel("|F_xy| / F_z per stance foot (measured)")
    a.set_ylabel("foot samples")
    a.set_title("(f) friction usage")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_dataset: {path}: {len(inst)} instances, {len(speed)} samples, payload "
          f"{mass.min():.1f}–{mass.max():.1f} kg, speed {speed.min():.2f}–{speed.max():.2f} m/s; wrote {out}")


if __name__ == "__main__":
    main()
