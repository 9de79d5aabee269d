"""Round 18's table (issue 36): every variant of runs.jsonl against the ceiling of ceiling.jsonl.

Usage: python docs/lab/runs/ceiling-targets/analyse.py SEEDS   (e.g. 0-4 or 10-19)
Prints one row per variant with the rule's L, K3, M, Q (README.md beside this file), the
other ratios it reports, and whether the variant is a candidate against the default.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from becca_cpp.experiments import reach, vs_ceiling

HERE = Path(__file__).resolve().parent


def load(name):
    path = HERE / name
    return [json.loads(x) for x in path.read_text().splitlines()] if path.exists() else []


def seeds(text):
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def table(seed_list):
    ceiling = {(r["seed"], r["protocol"]): r["goals_per_block"] for r in load("ceiling.jsonl")}
    runs = {}
    for r in load("runs.jsonl"):
        runs.setdefault(r["variant"], {})[(r["seed"], r["protocol"])] = r
    paper, changes = reach.Protocol.named("paper"), reach.Protocol.named("changes")
    slices = [(e.name, changes.epoch_blocks(e.name)) for e in changes.epochs]
    out = {}
    for variant, by in runs.items():
        row = {"variant": variant}
        if all((s, "paper") in by and (s, "paper") in ceiling for s in seed_list):
            g = np.array([by[(s, "paper")]["goals_per_block"] for s in seed_list], float)
            c = np.array([ceiling[(s, "paper")] for s in seed_list], float)
            r = vs_ceiling.ratios(g, c)
            a1, b, a2 = (paper.epoch_blocks(n) for n in ("A1", "B", "A2"))
            row.update(L=float(np.minimum(r[:, a1.stop - 1], r[:, a2.stop - 1]).mean()), M=float(r.mean()),
                       A1=float(r[:, a1].mean()), B=float(r[:, b].mean()), A2=float(r[:, a2].mean()),
                       A1last=float(r[:, a1.stop - 1].mean()), Bfirst=float(r[:, b.start].mean()),
                       A2first=float(r[:, a2.start].mean()), A2last=float(r[:, a2.stop - 1].mean()),
                       goals_A1_B_A2=[round(float(g[:, x].mean()), 1) for x in (a1, b, a2)],
                       agent_s=float(np.mean([by[(s, "paper")]["agent_seconds"] for s in seed_list])),
                       claims=reach.claim_checks(g, paper), claims_vs_ceiling=reach.claim_checks(r, paper))
        if all((s, "changes") in by and (s, "changes") in ceiling for s in seed_list):
            g = np.array([by[(s, "changes")]["goals_per_block"] for s in seed_list], float)
            c = np.array([ceiling[(s, "changes")] for s in seed_list], float)
            kept = vs_ceiling.kept_fractions(vs_ceiling.ratios(g, c), slices)
            row["kept"] = [ch["kept_mean"] for ch in kept["changes"]]
            row["K3"] = kept["changes"][2]["kept_mean"]
            row["rising"] = kept["rising_last_minus_first"]
            row["k3_test"] = kept[f"change_3_above_{vs_ceiling.KEPT_TARGET}"]
        if "L" in row and "K3" in row:
            row["Q"] = row["L"] + row["K3"]
        out[variant] = row
    return out


def candidate(row, base):
    if "Q" not in row or "Q" not in base:
        return None
    return bool(row["Q"] >= base["Q"] + 0.05 and row["L"] >= base["L"] - 0.03 and row["K3"] >= base["K3"] - 0.03
                and row["M"] >= base["M"] - 0.02)


def _verdicts(claims):
    return {k.split("_")[0]: v["verdict"] for k, v in claims.items() if isinstance(v, dict) and "verdict" in v}


def adoption(rows, base):
    """The rule's adoption check of every variant against the default (README.md)."""
    lines = []
    keys = ("A1", "B", "A2", "A1last", "A2last")
    held = {k for k, v in _verdicts(base["claims"]).items() if v == "holds"}
    for v, row in rows.items():
        if v == "default" or "L" not in row:
            continue
        worse = [f"{k} {row[k] - base[k]:+.3f}" for k in keys if row[k] < base[k] - 0.01]
        lost = sorted(held - {k for k, x in _verdicts(row["claims"]).items() if x == "holds"})
        speed = row["agent_s"] / base["agent_s"]
        ok = not worse and row["L"] > base["L"] and not lost and speed <= 1.5
        lines.append(f"{v}: L {row['L']:.3f} vs {base['L']:.3f}; " +
                     ", ".join(f"{k} {row[k] - base[k]:+.3f}" for k in keys) +
                     f"; claims {_verdicts(row['claims'])} (default {_verdicts(base['claims'])}); "
                     f"vs ceiling {_verdicts(row['claims_vs_ceiling'])}; agent time x{speed:.2f}; "
                     f"worse: {worse or 'none'}; claims lost: {lost or 'none'} -> "
                     f"{'ADOPT' if ok else 'not adopted'}")
    lines.append(f"default: claims {_verdicts(base['claims'])}; vs ceiling {_verdicts(base['claims_vs_ceiling'])}")
    for v, row in rows.items():
        if "rising" in row and row["rising"]:
            lines.append(f"{v} changes: kept {row['kept']}; rising last-first {row['rising'].get('mean')} "
                         f"p {row['rising'].get('p')}; change 3 - 0.75: {row['k3_test'].get('mean')} "
                         f"p {row['k3_test'].get('p')}")
    return "\n".join(lines)


def main(argv):
    seed_list = seeds(argv[0] if argv else "0-4")
    rows = table(seed_list)
    base = rows.get("default", {})
    print(f"seeds {seed_list[0]}-{seed_list[-1]}; ratios to the ceiling's block on the same seed")
    head = ("variant", "Q", "L", "K3", "M", "A1", "B", "A2", "A1last", "Bfirst", "A2first", "A2last", "agent_s")
    print(" | ".join(head) + " | kept at the 5 changes | candidate")
    for v, row in sorted(rows.items(), key=lambda kv: -kv[1].get("Q", -9)):
        cells = [v] + [("%.3f" % row[k]) if isinstance(row.get(k), float) else "-" for k in head[1:]]
        kept = ", ".join("%.2f" % k for k in row["kept"]) if "kept" in row else "-"
        print(" | ".join(cells) + f" | {kept} | {candidate(row, base) if v != 'default' else 'base'}")
    if "--adopt" in argv:
        print(adoption(rows, base))
    if "--json" in argv:
        print(json.dumps(rows, default=str))


if __name__ == "__main__":
    main(sys.argv[1:])
