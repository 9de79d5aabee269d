"""Look (addendum 1): per-condition lift and goal-history frequency of each group (the target's
bits as the condition, read by name for this look only). python look_condition.py SEED STEPS"""
import numpy as np, becca_cpp as bc, sys
from becca_cpp.agent import LearnedProjection
from becca_cpp.experiments import reach
LAYOUT = [(g["name"], g["start"], g["stop"]) for g in bc.ArmWorld(0).layout()]
C = {}
orig_b, orig_a = LearnedProjection.before_observe, LearnedProjection.after_observe
STOP = int(sys.argv[2])
def bo(self, state):
    orig_b(self, state)
    d = self.__dict__
    if "_n" not in d:
        d["_n"] = {}; d["_g"] = {}; d["_t"] = 0; C["p"] = self
    d["_t"] += 1
    if d["_t"] > STOP: return
    s = np.asarray(state, bool)
    key = np.packbits(s[16:36]).tobytes()  # the lab's look only: the target's bits as the condition
    n = d["_n"].setdefault(key, [0, np.zeros(s.size)]); n[0] += 1; n[1] += s
def ao(self, engine, event):
    r = orig_a(self, engine, event)
    d = self.__dict__
    if event in ("stored", "success") and d["_t"] <= STOP:
        h = np.asarray(engine.history(), bool)
        if len(h) >= 2:
            t = h[-2][16:36]
            k0 = len(h) - 2
            while k0 > 0 and (h[k0 - 1][16:36] == t).all(): k0 -= 1
            hh = h[k0:-1]
            key = np.packbits(t).tobytes()
            g = d["_g"].setdefault(key, [0, np.zeros(h.shape[1])]); g[0] += len(hh); g[1] += hh.sum(0)
    return r
LearnedProjection.before_observe = bo; LearnedProjection.after_observe = ao
job = reach.Job("default", int(sys.argv[1]), reach.Protocol.paper(), record_paths=False)
reach.run_job(job)
d = C["p"].__dict__
conds = [k for k in d["_g"] if d["_g"][k][0] >= 100 and k in d["_n"]]
lifts = []
for k in conds:
    G, g = d["_g"][k]; T, n = d["_n"][k]
    f = (n + 0.5) / (T + 1)
    lifts.append(((g + f) / (G + 1)) / f)
    print("condition", np.nonzero(np.unpackbits(np.frombuffer(k, np.uint8))[:20])[0], "G", G, "T", T)
L = np.array(lifts)
for name, a, b in LAYOUT:
    if name.startswith("command"): continue
    mn = L[:, a:b].min(0); mx = L[:, a:b].max(0)
    top = np.argsort(-mn)[:3]
    print(f"{name:26s} min-lift top3 {np.round(mn[top],2)}  max-lift top3 {np.round(np.sort(mx)[::-1][:3],2)}")
print("--- goal-history frequency per condition: share of bits with max/min ratio >= 2 (among bits with max p >= 0.02)")
P = np.array([(d["_g"][k][1]) / d["_g"][k][0] for k in conds])
for name, a, b in LAYOUT:
    if name.startswith("command"): continue
    p = P[:, a:b]; mx = p.max(0); mn = p.min(0)
    used = mx >= 0.02
    spec = used & (mx >= 2 * mn + 0.01)
    print(f"{name:26s} used {used.sum():3d}/{b-a:3d}  specific {spec.sum():3d}  mass-weighted specific share {(mx*spec).sum()/max(1e-9,(mx*used).sum()):.2f}")
