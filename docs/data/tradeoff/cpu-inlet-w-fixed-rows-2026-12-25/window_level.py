"""Mean simulated eta at the focus gauge over 0-10 s (before the group) and over the RMSE window 10-22 s,
for postproc compare's eta_series.csv files. usage: python3 window_level.py FILE.csv..."""
import sys

import pandas as pd

for f in sys.argv[1:]:
    e = pd.read_csv(f)
    before = e.time < 10
    print(f"{f}: mean eta 0-10 s {1e3 * e.eta[before].mean():+.2f} mm, 10-22 s {1e3 * e.eta[~before].mean():+.2f} mm")
