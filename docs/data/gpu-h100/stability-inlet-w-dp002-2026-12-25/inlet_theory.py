"""The inlet's theory for the failed point (test 3, A_f = 0.5 m, dp 0.02): eta at the innermost section and
the inlet buffer's continuity w at its surface, by the engine's rule re-evaluated in Python
(engine/src/physics/inlet_profile.h: the 3-height parabola, held at the section's surface above it;
w = -int_0^z du/dx dz' between the two innermost sections, Simpson over 8 intervals).
    gencase cases/paper/test03_focused_wave.xml CASE --set particles.dp=0.02 --set geometry.length=22 \\
        --set waves.focus_amplitude=0.5 --set run.t_end=18 --set run.dt_out=0.1 \\
        --set open_boundary.inlet_vertical_velocity=continuity
    python3 inlet_theory.py CASE/inlet.dat"""
import sys

import numpy as np


def header(path: str) -> dict[str, str]:
    h = {}
    for line in open(path):
        if not line.startswith("#"):
            break
        k, _, v = line[1:].partition("=")
        h[k.strip()] = v.strip()
    return h


h = header(sys.argv[1])
d = np.loadtxt(sys.argv[1], comments="#")
H = np.array([float(v) for v in h["heights"].split(",")])
xs = [float(v) for v in h["x_sections"].split(",")]
level = float(h["still_water_level"])
ns, nh = int(h["n_sections"]), int(h["n_heights"])
assert nh == 3


def u_at(row: np.ndarray, s: int, z: float) -> float:
    base = 1 + s * (nh + 1)
    zq = min(z, row[base])
    u = row[base + 1: base + 1 + nh]
    lag = [np.prod([(zq - H[m]) / (H[j] - H[m]) for m in range(3) if m != j]) for j in range(3)]
    return float(np.dot(u, lag))


def w_at(row: np.ndarray, z: float) -> float:
    n, hz, acc = 8, z / 8, 0.0
    for j in range(n + 1):
        du = u_at(row, ns - 1, j * hz) - u_at(row, ns - 2, j * hz)
        acc += (1 if j in (0, n) else (4 if j % 2 else 2)) * du
    return -(acc * hz / 3) / (xs[-1] - xs[-2])


t = d[:, 0]
sel = (t > 9) & (t < 14.5)
rows = [(r[0], r[1 + (ns - 1) * (nh + 1)] - level, w_at(r, r[1 + (ns - 1) * (nh + 1)])) for r in d[sel]]
a = np.array(rows)
for k, name in ((1, "eta at the innermost section"), (2, "continuity w at its surface")):
    i, j = int(np.argmax(a[:, k])), int(np.argmin(a[:, k]))
    print(f"9-14.5 s, {name}: max {a[i, k]:+.3f} at {a[i, 0]:.2f} s, min {a[j, k]:+.3f} at {a[j, 0]:.2f} s")
print("t [s], eta [m], w_surface [m/s]")
for tt in np.arange(11.0, 14.01, 0.25):
    i = int(np.argmin(abs(a[:, 0] - tt)))
    print(f"{a[i, 0]:.2f}, {a[i, 1]:+.3f}, {a[i, 2]:+.3f}")
