"""Look: what the default's stored contexts are made of at the end of A1, and how the plans
judged in B's first block fare by whether their context holds a posture bit (seed argv[1])."""
import sys; sys.path.insert(0, __import__("os").path.dirname(__import__("os").path.abspath(__file__)))
import numpy as np, screen
from collections import Counter
from becca_cpp.agent import LearnedProjection
L = screen.LAYOUT
POSTURE = np.zeros(246, bool)
for g in ("shoulder_coarse", "elbow_coarse", "shoulder_fine", "elbow_fine"):
    POSTURE[slice(*L[g])] = True
VEL = np.zeros(246, bool)
for g in ("shoulder_velocity", "elbow_velocity"):
    VEL[slice(*L[g])] = True
REL = np.zeros(246, bool)
for g in screen.RELATIVE:
    REL[slice(*L[g])] = True
TGT = np.zeros(246, bool); TGT[16:36] = True
def kind(ctx):
    return ("P" if (ctx & POSTURE).any() else "") + ("V" if (ctx & VEL).any() else "") + ("R" if (ctx & REL).any() else "") + ("T" if (ctx & TGT).any() else "")
D = {"t": 0, "judged": Counter(), "start": {}}
orig_b = LearnedProjection.before_observe
def bo(self, state):
    orig_b(self, state)
    D["t"] += 1
orig_d = LearnedProjection.after_decision
def ad(self, engine, decision, kind_):
    orig_d(self, engine, decision, kind_)
    lib = engine.library
    if D["t"] == 10000 and "lib" not in D:
        c = Counter()
        for i in lib.ids():
            c[kind(np.asarray(lib.sequence(int(i))[0], bool))] += 1
        D["lib"] = c
    j = engine.last_judgement
    if j is not None and j[0] in D["start"]:
        k = D["start"].pop(j[0])
        if 10000 < D["t"] <= 11000:
            D["judged"][(k, bool(j[1]))] += 1
    if kind_ == "follow":
        D["start"][decision.plan] = kind(np.asarray(lib.sequence(int(decision.plan))[0], bool))
LearnedProjection.before_observe = bo; LearnedProjection.after_decision = ad
print(screen.one(sys.argv[2] if len(sys.argv) > 2 else "default", int(sys.argv[1])))
print("library at step 10000 by context kind (P posture, V velocity, R relative, T target):")
tot = sum(D["lib"].values())
for k, n in D["lib"].most_common(): print(f"   {k or '-':5s} {n:6d} {100*n/tot:5.1f}%")
print("B's first block, direct plans judged: kind, successes, failures")
kinds = sorted({k for k, _ in D["judged"]})
for k in kinds: print(f"   {k or '-':5s} {D['judged'][(k, True)]:5d} {D['judged'][(k, False)]:5d}")
