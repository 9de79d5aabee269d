"""Look (addendum 1): how often each bit flips at a step where a slow bit flips, against its
usual rate (the default agent, seed 0; the statistics only)."""
import numpy as np, becca_cpp as bc
from becca_cpp.agent import LearnedProjection
from becca_cpp.experiments import reach
LAYOUT = [(g["name"], g["start"], g["stop"]) for g in bc.ArmWorld(0).layout()]
C = {}
orig = LearnedProjection.before_observe
def bo(self, state):
    orig(self, state)
    s = np.asarray(state, bool)
    d = self.__dict__
    if "_prev" not in d:
        d["_prev"] = s; d["_T"] = 0; d["_S"] = 0; d["_f"] = np.zeros(s.size); d["_cc"] = np.zeros(s.size); d["_slow"] = np.zeros(s.size, bool)
        C["p"] = self
        return
    d["_T"] += 1
    if d["_T"] % 100 == 0:
        d["_slow"] = np.asarray(self.statistics.slow_bits(20, 0.95), bool)
    flips = s ^ d["_prev"]
    d["_f"] += flips
    if (flips & d["_slow"]).any():
        d["_S"] += 1; d["_cc"] += flips
    d["_prev"] = s
LearnedProjection.before_observe = bo
proto = reach.Protocol.paper()
job = reach.Job("default", 0, proto, record_paths=False)
r = reach.run_job(job)
p = C["p"]; d = p.__dict__
T, S = d["_T"], d["_S"]
ratio = ((d["_cc"] + 0.5) / (S + 1)) / ((d["_f"] + 0.5) / (T + 1))
print("T", T, "S", S, "slow:", [LAYOUT_name for LAYOUT_name, a, b in LAYOUT if d["_slow"][a:b].any()])
for name, a, b in LAYOUT:
    print(f"{name:28s} ratio max {ratio[a:b].max():6.2f} median {np.median(ratio[a:b]):6.2f}  cc {d['_cc'][a:b].sum():6.0f}  >=3: {(ratio[a:b]>=3).sum()}/{b-a}  slow {d['_slow'][a:b].sum()}")
