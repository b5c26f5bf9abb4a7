#!/usr/bin/env python3
"""How much of the recorded motion the SRB physics of the PINN's loss explains, per row.

For every pair of a dataset (T = 0.03 s windows, commanded forces held at their window
mean, windows overlapping pushes left out) it compares the mean rates of v and ω over the
window with the SRB model's f (the mean of f at the window's two ends), for the paper's
payload model and the composite one, and prints the mean squared residual divided by the
variance of the rates — the physics loss the recorded motion itself would score in the
trainer's units (0: the physics explains the motion, 1: no better than the mean rate) —
and the share of each residual's variance carried by its average over the gait phase
(the record starts at the trot start; phase = time in the record modulo --period): a
residual locked to the gait is what the legs' swing, which the SRB model neglects, leaves.

Usage: /usr/bin/python3 scripts/physics_residual.py data/paper.h5 models/pinn/kirin-paper.h5
       [--box 0.4 0.3 0.2] [--input u_cmd|F_meas]
The robot's SRB parameters are read from the model file's /srb group.
"""
import argparse

import h5py
import numpy as np


def rotations(theta):
    r, p, y = theta[:, 0], theta[:, 1], theta[:, 2]
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                     sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                     -sp, cp * sr, cp * cr], 1).reshape(-1, 3, 3)


def f_vw(x, u, r_c, mass, com_B, inertia_B, p_term, g):
    """v̇ and ω̇ of the SRB model (no gyroscopic term), rows of x."""
    R = rotations(x[:, 3:6])
    w = x[:, 9:12]
    c = np.einsum('nij,j->ni', R, com_B)
    F = u.reshape(-1, 4, 3)
    tau = np.cross(r_c.reshape(-1, 4, 3) - c[:, None, :], F).sum(1)
    alpha = np.einsum('nij,jk,nlk,nl->ni', R, np.linalg.inv(inertia_B), R, tau) + p_term
    acc = F.sum(1) / mass - np.array([0.0, 0.0, g]) - np.cross(alpha, c) - np.cross(w, np.cross(w, c))
    return np.concatenate([acc, alpha], 1)


def S(d):
    return np.dot(d, d) * np.eye(3) - np.outer(d, d)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('dataset')
    ap.add_argument('model', help='a PINN model file (for the robot SRB parameters in /srb)')
    ap.add_argument('--box', type=float, nargs=3, default=[0.4, 0.3, 0.2], help='payload box size (m)')
    ap.add_argument('--input', default='u_cmd', choices=['u_cmd', 'F_meas'])
    ap.add_argument('--period', type=float, default=0.4, help='gait period (s)')
    a = ap.parse_args()
    srb = h5py.File(a.model, 'r')['srb'].attrs
    m_r, g = float(srb['mass']), float(srb['gravity'])
    I_r = np.array(srb['inertia_B']).reshape(3, 3)
    com_r = np.array(srb['com_B'])
    bx, by, bz = a.box
    K = np.diag([by * by + bz * bz, bx * bx + bz * bz, bx * bx + by * by]) / 12.0
    data = h5py.File(a.dataset, 'r')
    rates, res, phase = [], {'paper': [], 'composite': []}, []
    for name in sorted(k for k in data if k.startswith('instance')):
        G = data[name]
        m_p, r_p = float(G.attrs['mass_est_kg']), np.array(G.attrs['offset_est_m'])
        x, u, r_c, w_est, t = G['x'][:], G[a.input][:], G['r_c'][:], G['w_est'][:], G['t'][:]
        pushes = G['pushes'][:]
        s = np.arange(0, len(t) - 3, 3)
        s = s[[not any(t[i] < p[0] + p[1] and p[0] < t[i + 3] for p in pushes) for i in s]]
        ub = (u[s] + u[s + 1] + u[s + 2]) / 3.0
        rate = np.concatenate([x[s + 3, 6:12] - x[s, 6:12]], 1) / 0.03
        rates.append(rate)
        rate_hz = float(data.attrs['sample_rate_hz'])
        phase.append(np.round((s / rate_hz) % a.period * rate_hz).astype(int))
        f0 = f_vw(x[s], ub, r_c[s], m_r + m_p, com_r, I_r, w_est[s, 1:4], g)
        f1 = f_vw(x[s + 3], ub, r_c[s], m_r + m_p, com_r, I_r, w_est[s + 3, 1:4], g)
        res['paper'].append(rate - 0.5 * (f0 + f1))
        M = m_r + m_p
        c = (m_r * com_r + m_p * r_p) / M
        I_c = I_r + m_r * S(com_r - c) + m_p * K + m_p * S(r_p - c)
        f0 = f_vw(x[s], ub, r_c[s], M, c, I_c, 0.0, g)
        f1 = f_vw(x[s + 3], ub, r_c[s], M, c, I_c, 0.0, g)
        res['composite'].append(rate - 0.5 * (f0 + f1))
    rates = np.concatenate(rates)
    phase = np.concatenate(phase)
    var = rates.var(0)
    print(f'{len(rates)} pairs, forces {a.input}; residual MSE / variance of the rates, rows v_x v_y v_z w_x w_y w_z (world)')
    for k, v in res.items():
        r = np.concatenate(v)
        e = (r ** 2).mean(0) / var
        print(f'  {k:9s} ' + ' '.join(f'{q:6.3f}' for q in e) + f'   mean {e.mean():.3f}')
        mean_by_phase = np.zeros_like(r)
        for b in np.unique(phase):
            mean_by_phase[phase == b] = r[phase == b].mean(0)
        share = (mean_by_phase ** 2).mean(0) / (r ** 2).mean(0)
        print(f'  {"":9s} ' + ' '.join(f'{q:6.3f}' for q in share) + '   share of the residual locked to the gait phase')


if __name__ == '__main__':
    main()
