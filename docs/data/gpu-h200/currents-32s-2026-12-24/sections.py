"""Fig. 15 sections and x = 5.5 m quarters of current-only runs, % of U_s (README.md). usage: python3 sections.py FOLDER..."""
import pandas as pd, json, glob, sys
for d in sys.argv[1:]:
    r=pd.read_csv(d+"/compare/current_sections.csv"); j=json.load(open(d+"/case.json")); us=abs(j["current"]["surface_velocity"])
    ph=j["config"]["physics"]
    r["e"]=100*(r.u_mean-r.u_target)/us
    zs=sorted(r.z.unique())
    print(d, "alpha",ph["visc_alpha"],"bf",ph["visc_boundary_factor"],"ref",ph["pressure_reference"])
    print("   max:", " / ".join("%.1f"%abs(g.e).max() for x,g in r.groupby("x")),
          " top:", " / ".join("%+.1f"%g[g.z==zs[-1]].e.iloc[0] for x,g in r.groupby("x")),
          " bed:", " / ".join("%+.1f"%g[g.z==zs[0]].e.iloc[0] for x,g in r.groupby("x")))
    w=pd.read_csv(d+"/compare/current_windows.csv"); w["e"]=100*(w.u_mean-w.u_target)/us
    print("   quarters at 5.5 m max:", " / ".join("%.1f"%abs(g.e).max() for t,g in w.groupby(w.columns[0])),
          " top:", " / ".join("%+.1f"%g[g.z==g.z.max()].e.iloc[0] for t,g in w.groupby(w.columns[0])))
