"""Look (addenda 2-3): cross-condition judgements per group for a variant of screen.py, at a few
steps. python look_cross.py VARIANT SEED"""
import sys; sys.path.insert(0, __import__("os").path.dirname(__import__("os").path.abspath(__file__)))
import numpy as np, screen
from becca_cpp.agent import LearnedProjection
SNAP = {}
orig = LearnedProjection.before_observe
def bo(self, state):
    orig(self, state)
    x = self.__dict__.get("_x")
    if x and x["t"] in (5000, 10000, 11000, 15000, 20000):
        SNAP[x["t"]] = (x["Xn"], x["Xs"], x["xn"].copy(), x["xs"].copy(), screen.xcond_exclude(self).copy(), len(x["stored"]))
LearnedProjection.before_observe = bo
g = screen.one(sys.argv[1], int(sys.argv[2]))
print(g)
for t, (Xn, Xs, xn, xs, ex, ns) in sorted(SNAP.items()):
    print("t", t, "cross judgements", Xn, "successes", Xs, "stored tails tracked", ns)
    for name, (a, b) in screen.LAYOUT.items():
        if name.startswith("command"): continue
        n = xn[a:b].sum(); sc = xs[a:b].sum()
        print(f"   {name:26s} cross n {n:6.0f} rate {(sc+1)/(n+2):.2f} excluded {ex[a:b].sum()}/{b-a}")
