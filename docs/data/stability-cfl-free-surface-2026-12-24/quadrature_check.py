"""The inlet buffer's w from continuity by the experimental build's rule (16-interval midpoint) against the
committed one (engine/src/physics/inlet_profile.h inlet_w_continuity: Simpson, 8 intervals), on every 50th
row of an inlet.dat with 3 sections and 3 heights, at 15 heights; prints the largest difference.
    python3 quadrature_check.py CASE/inlet.dat   (the dp 0.05, c0 43.8 case of README.md's inlet_* runs)"""
import sys
import numpy as np

head = {}
for line in open(sys.argv[1]):
    if not line.startswith("#"):
        break
    k, _, v = line[1:].partition("=")
    head[k.strip()] = v.strip()
xs = np.array([float(v) for v in head["x_sections"].split(",")])
hs = np.array([float(v) for v in head["heights"].split(",")])
assert len(xs) == 3 and len(hs) == 3
d = np.loadtxt(sys.argv[1], comments="#")
worst = wmax = 0.0
for r in d[::50]:
    def u(s, z):  # the parabola through the section's 3 heights, held above its surface
        return np.polyval(np.polyfit(hs, r[2 + 4 * s:5 + 4 * s], 2), np.minimum(z, r[1 + 4 * s]))
    for z in np.linspace(0.05, 1.45, 15):
        zm = (np.arange(16) + 0.5) * z / 16
        mid = -np.sum(u(2, zm) - u(1, zm)) * z / 16 / (xs[2] - xs[1])
        zj = np.arange(9) * z / 8
        simp = -np.sum(np.array([1, 4, 2, 4, 2, 4, 2, 4, 1]) * (u(2, zj) - u(1, zj))) * z / 24 / (xs[2] - xs[1])
        worst, wmax = max(worst, abs(mid - simp)), max(wmax, abs(simp))
print(f"max |midpoint 16 - Simpson 8| = {worst:.2e} m/s; max |w| = {wmax:.3f} m/s; ratio {worst / wmax:.1e}")
