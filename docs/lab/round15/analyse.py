"""Paired table of the screen's runs against the default (the rule of CRITERION.md):
python analyse.py runs.jsonl [selection|confirmation|all]
(selection: seeds 0-4 and 100-149, the default; confirmation: seeds 150-199)"""
import json, sys
import numpy as np
rows = [json.loads(l) for f in sys.argv[1].split(",") for l in open(f)]
which = sys.argv[2] if len(sys.argv) > 2 else "selection"
keep = {"selection": lambda s: s < 150, "confirmation": lambda s: s >= 150, "all": lambda s: True}[which]
rows = [r for r in rows if keep(r["seed"])]
seeds = sorted({r["seed"] for r in rows})
by = {}
for r in rows:
    by.setdefault(r["variant"], {})[r["seed"]] = np.array(r["goals"], float)
def metrics(v, ss):
    g = np.array([by[v][s] for s in ss])
    return {"mean20": g.mean(axis=1), "A1last": g[:, 9], "Bfirst": g[:, 10], "A2first": g[:, 15]}
base_seeds = sorted(by["default"])
print(f"{'variant':10s} {'n':>3s} {'mean20':>7s} {'A1last':>7s} {'Bfirst':>7s} {'transf':>7s} {'gap':>7s} | {'dmean':>6s} {'dtr':>6s} {'dgap':>6s} cand score")
for v in by:
    ss = [s for s in base_seeds if s in by[v]]
    m, d = metrics(v, ss), metrics("default", ss)
    tr = 100 * m["Bfirst"].mean() / m["A1last"].mean(); trd = 100 * d["Bfirst"].mean() / d["A1last"].mean()
    gap = (m["A2first"] - m["A1last"]).mean(); gapd = (d["A2first"] - d["A1last"]).mean()
    dm = (m["mean20"] - d["mean20"]).mean(); dt = tr - trd; dg = gap - gapd
    cand = (dg >= 5 or dt >= 3) and dm >= -2 and dg >= -5 and dt >= -2
    print(f"{v:10s} {len(ss):3d} {m['mean20'].mean():7.1f} {m['A1last'].mean():7.1f} {m['Bfirst'].mean():7.1f} {tr:6.1f}% {gap:7.1f} | {dm:+6.1f} {dt:+6.1f} {dg:+6.1f} {'yes' if cand and v!='default' else '-'} {dg + 2.5*dt:+.1f}")
    if v != "default":
        x = (m["mean20"] - d["mean20"]); y = (m["A2first"] - m["A1last"]) - (d["A2first"] - d["A1last"])
        print(f"{'':10s}     sd dmean {x.std(ddof=1):.1f} (se {x.std(ddof=1)/np.sqrt(len(x)):.1f}); sd dgap {y.std(ddof=1):.1f} (se {y.std(ddof=1)/np.sqrt(len(y)):.1f})")
