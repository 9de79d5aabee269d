"""Look: does a bit's transition under a command depend on the condition (slow bits)?"""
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
        d.update(prev=s, t=0, slow=np.zeros(s.size, bool), cells={}, cm=self.command_mask, p=self)
        return
    d["t"] += 1
    if d["t"] % 100 == 0:
        d["slow"] = np.asarray(self.statistics.slow_bits(20, 0.95), bool)
    p = d["prev"]; d["prev"] = s
    if d["t"] > STOP or not d["slow"].any():
        return
    slow = d["slow"]
    if ((p ^ s) & slow).any():
        return  # a condition change: not a transition of the dynamics
    c = np.packbits(p & slow).tobytes(); k = np.packbits(s & d["cm"]).tobytes()
    cell = d["cells"].setdefault((c, k), [np.zeros((2, s.size)), np.zeros((2, s.size))])
    v = p.astype(int); ar = np.arange(s.size)
    cell[0][v, ar] += 1; cell[1][v, ar] += s
LearnedProjection.before_observe = bo
screen.one("default", int(sys.argv[1]))
cells = D["cells"]
conds = sorted({c for c, k in cells}); cmds = sorted({k for c, k in cells})
print("conditions", len(conds), "commands", len(cmds), "t", D["t"])
n = D["prev"].size
def H(p):
    with np.errstate(divide="ignore", invalid="ignore"):
        return -np.nan_to_num(p * np.log2(p)) - np.nan_to_num((1 - p) * np.log2(1 - p))
mi = np.zeros(n); total = 0
for k in cmds:
    for v in (0, 1):
        N = np.array([cells[(c, k)][0][v] if (c, k) in cells else np.zeros(n) for c in conds])  # (C, n)
        N1 = np.array([cells[(c, k)][1][v] if (c, k) in cells else np.zeros(n) for c in conds])
        Nt = N.sum(0)
        pall = N1.sum(0) / np.maximum(Nt, 1)
        pc = N1 / np.maximum(N, 1)
        mi += Nt * H(pall) - (N * H(pc)).sum(0)
total = sum(cells[key][0][:, 0].sum() for key in cells)
mi /= total
for name, (a, b) in screen.LAYOUT.items():
    m = mi[a:b]
    print(f"{name:26s} MI x1000: max {1000*m.max():7.2f} sum {1000*m.sum():7.2f} top3 {np.round(1000*np.sort(m)[::-1][:3],2)}")
