"""scripts/stability.py's own checks (snapshot_checks, mass_balance) on the three dp 0.05 runs of this
folder, one CSV row each. usage: python3 checks.py NAME=CASE_DIR... (PYTHONPATH=scripts:postproc)"""
import csv
import sys
from pathlib import Path

from stability import mass_balance, snapshot_checks

w = csv.writer(sys.stdout)
w.writerow(["run", "snapshots", "finite", "v_max", "v_max_t", "v_max_x", "v_max_z", "v_p999", "level_drift_m",
            "max_level_excursion_m", "balance_residual", "mass_through"])
for arg in sys.argv[1:]:
    name, _, d = arg.partition("=")
    n, finite, _, fastest, p999 = snapshot_checks(Path(d))
    mb = mass_balance(Path(d))
    w.writerow([name, n, finite, *(f"{v:.4g}" for v in (fastest or (float("nan"),) * 4)), f"{p999:.4g}",
                f"{mb['level_drift_m']:.4g}", f"{mb['max_level_excursion_m']:.4g}", f"{mb['balance_residual']:.3g}",
                f"{mb['mass_through']:.5g}"])
