"""Look: which bits turn off when the condition (slow bits) changes, against their usual rate?"""
import sys; sys.path.insert(0, __import__("os").path.dirname(__import__("os").path.abspath(__file__)))
import numpy as np, screen
from becca_cpp.agent import LearnedProjection
STOP = int(sys.argv[2])
D = {}
orig = LearnedProjection.before_observe
def bo(self, state):
    orig(self, state)
    s = np.asarray(state, bool)
    d = D
    if "prev" not in d:
        n = s.size
        d.update(prev=s, t=0, slow=np.zeros(n, bool), on_sw=np.zeros(n), off_sw=np.zeros(n), on_ns=np.zeros(n), off_ns=np.zeros(n), S=0)
        return
    d["t"] += 1
    if d["t"] % 100 == 0:
        d["slow"] = np.asarray(self.statistics.slow_bits(20, 0.95), bool)
    p = d["prev"]; d["prev"] = s
    if d["t"] > STOP or not d["slow"].any():
        return
    off = p & ~s
    if ((p ^ s) & d["slow"]).any():
        d["S"] += 1; d["on_sw"] += p; d["off_sw"] += off
    else:
        d["on_ns"] += p; d["off_ns"] += off
LearnedProjection.before_observe = bo
screen.one("default", int(sys.argv[1]))
d = D
print("switches", d["S"])
rsw = (d["off_sw"] + 1) / (d["on_sw"] + 2); rns = (d["off_ns"] + 1) / (d["on_ns"] + 2)
for name, (a, b) in screen.LAYOUT.items():
    w = d["on_sw"][a:b]
    if w.sum() == 0: print(f"{name:26s} never on at a switch"); continue
    print(f"{name:26s} at switches: on {w.sum():6.0f}, off share {(d['off_sw'][a:b].sum()/w.sum()):.2f}; elsewhere off share {(d['off_ns'][a:b].sum()/max(1,d['on_ns'][a:b].sum())):.2f}; bits with >=10 on-at-switch: {(w>=10).sum()}, of which off-share >= 0.8: {((w>=10)&(rsw[a:b]>=0.8)).sum()}")
