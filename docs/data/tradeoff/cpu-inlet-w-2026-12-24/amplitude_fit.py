"""Amplitude and time lag of the simulated group against the theory at the focus gauge (x = 5.5 m):
over [16 - HALF, 16 + HALF] s (postproc compare's RMSE window [t_f - 2 Tp, t_f + 2 Tp] = [10, 22] s for
tests 3 and 12, t_f 16 s, Tp 3 s: HALF = 6), the lag that minimises the rms of eta - eta_theory(t + lag) and the least-squares
amplitude ratio at that lag.
    python3 amplitude_fit.py FILE.csv HALF_WINDOW_S     (postproc compare's eta_series.csv)"""
import sys
import numpy as np
import pandas as pd

e = pd.read_csv(sys.argv[1])
half = float(sys.argv[2])
t, m, th = e.time.to_numpy(), e.eta.to_numpy(), e.eta_theory.to_numpy()
tw = np.arange(16 - half, 16 + half, 0.005)
mi = np.interp(tw, t, m)
lags = np.arange(-0.15, 0.1501, 0.005)
rms = [np.sqrt(np.mean((mi - np.interp(tw + g, t, th)) ** 2)) for g in lags]
lag = lags[int(np.argmin(rms))]
ti = np.interp(tw + lag, t, th)
print(f"{sys.argv[1]}: lag {lag:+.3f} s, amplitude ratio {np.sum(mi * ti) / np.sum(ti ** 2):.3f}")
