"""How far the inlet buffer particles of the last snapshot sit from the lattice rows z = (j + 1/2) dp,
in dp (rms and largest).   PYTHONPATH=postproc python3 buffer_rows.py CASE DP"""
import sys
import numpy as np
from postproc.snapshot import list_snapshots, read_snapshot

s = read_snapshot(list_snapshots(sys.argv[1])[-1])
dp = float(sys.argv[2])
z = s["z"][s["type"] == 2] / dp - 0.5
off = z - np.round(z)
print(f"{sys.argv[1]} t = {s.time:g} s: {off.size} inlet buffer particles, offset from the rows rms "
      f"{np.sqrt(np.mean(off ** 2)):.2f} dp, largest {np.abs(off).max():.2f} dp")
