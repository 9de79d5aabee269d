"""The fifteenth round's screen (docs/agent.md, "Fifteenth round"): the default agent on the
arm protocol with one change per variant, as lab patches of becca_cpp (class attributes and a
wrapped LearnedProjection.after_decision); nothing here is in the library.

    python screen.py default,n0 0,1,2 out.jsonl    # variants, seeds, output (appended)
    python analyse.py out.jsonl                    # the rule's table against "default"

Each line of the output: {"variant", "seed", "goals": goals per 1000-iteration block (20)}.
runs.jsonl holds every run of the round. The rule and its addenda: CRITERION.md.
"""
import json, sys, time
import numpy as np
import becca_cpp as bc
from becca_cpp.agent import LEARNED_CONTEXT, LearnedProjection
from becca_cpp.experiments import reach

VARIANTS = {
    "default": ({}, {}),
    "n0": ({"narrow_after": 0}, {}),
    "n1": ({"narrow_after": 1}, {}),
    "n2": ({"narrow_after": 2}, {}),
    "n5": ({"narrow_after": 5}, {}),
    "share90": ({}, {"SLOW_MIN_SHARE": 0.90}),
    "int10": ({}, {"SLOW_MIN_INTERVALS": 10}),
    "demote1": ({}, {"DEMOTE": 1}),
    "demote2": ({}, {"DEMOTE": 2}),
    "demote4": ({}, {"DEMOTE": 4}),
    "spread1": ({}, {"SPREAD": 1}),
    "spread3": ({}, {"SPREAD": 3}),
    "rewind2000": ({}, {"REWIND": 2000}),
    "rewind4000": ({}, {"REWIND": 4000}),
    "cluster_rewind": ({}, {"CLUSTER": "rewind"}),
    "cluster_spread": ({}, {"CLUSTER": "spread"}),
}
_orig_after = LearnedProjection.after_decision
def _after(self, engine, decision, kind):
    k = getattr(LearnedProjection, "DEMOTE", 0)
    if not k or self.narrowing is None:
        return _orig_after(self, engine, decision, kind)
    before = self.narrowing.narrowed
    _orig_after(self, engine, decision, kind)
    if self.narrowing.narrowed > before:
        j = engine.last_judgement
        lib = engine.library
        for _ in range(k):
            try:
                if not lib.weaken(j[0]):
                    break
            except KeyError:
                break
LearnedProjection.after_decision = _after

def _spread_after(self, engine, decision, kind):
    w = getattr(LearnedProjection, "SPREAD", 0)
    if not w or self.narrowing is None:
        return _orig_after(self, engine, decision, kind)
    before = self.narrowing.narrowed
    _orig_after(self, engine, decision, kind)
    if self.narrowing.narrowed == before:
        return
    j = engine.last_judgement
    st = self.narrowing.get_state()
    plans, succ, starts = np.asarray(st["plans"]), np.asarray(st["successes"]), np.asarray(st["starts"], bool)
    slow = np.asarray(self.statistics.slow_bits(self.SLOW_MIN_INTERVALS, self.SLOW_MIN_SHARE), bool)
    current = np.asarray(engine.history()[-1], bool)
    lib = engine.library
    row = np.nonzero(plans == j[0])[0]
    if len(row) == 0:
        return
    x = starts[row[0]] & slow & ~current
    if not x.any():
        return
    done = self.__dict__.setdefault("_spread_done", set())
    for p, n, c in zip(plans, succ, starts):
        if p == j[0] or n < self.narrow_after or p not in lib:
            continue
        missing = c & slow & ~current
        if not (missing & x).any():
            continue
        key = (int(p), missing.tobytes())
        if key in done:
            continue
        done.add(key)
        seq = lib.sequence(int(p)).copy()
        seq[0] |= missing
        weight = lib.weight(int(p))
        copy = lib.add(seq)
        extra = round(weight - lib.weight(copy))
        for _ in range(max(0, extra)):
            lib.reinforce(copy)
        for _ in range(w):
            try:
                if not lib.weaken(int(p)):
                    break
            except KeyError:
                break
_base_after = LearnedProjection.after_decision
def _dispatch(self, engine, decision, kind):
    if getattr(LearnedProjection, "SPREAD", 0):
        return _spread_after(self, engine, decision, kind)
    return _base_after(self, engine, decision, kind)
LearnedProjection.after_decision = _dispatch

_mid = LearnedProjection.after_decision
def _rewind_after(self, engine, decision, kind):
    r = getattr(LearnedProjection, "REWIND", 0)
    if not r or self.narrowing is None:
        return _mid(self, engine, decision, kind)
    before = self.narrowing.narrowed
    _mid(self, engine, decision, kind)
    if self.narrowing.narrowed > before:
        p = self._lab_planner
        p.steps = max(0, p.steps - r)
LearnedProjection.after_decision = _rewind_after
_make = reach.make_agent
def _make_agent(*a, **k):
    agent, params = _make(*a, **k)
    if agent.learned_projection is not None:
        agent.learned_projection._lab_planner = agent.planner
    return agent, params
reach.make_agent = _make_agent

_pre_cluster = LearnedProjection.after_decision
def _cluster_after(self, engine, decision, kind):
    mode = getattr(LearnedProjection, "CLUSTER", "")
    if not mode or self.narrowing is None:
        return _pre_cluster(self, engine, decision, kind)
    before = self.narrowing.narrowed
    _pre_cluster(self, engine, decision, kind)
    if self.narrowing.narrowed == before:
        return
    j = engine.last_judgement
    st = self.narrowing.get_state()
    plans, succ, starts = np.asarray(st["plans"]), np.asarray(st["successes"]), np.asarray(st["starts"], bool)
    slow = np.asarray(self.statistics.slow_bits(self.SLOW_MIN_INTERVALS, self.SLOW_MIN_SHARE), bool)
    current = np.asarray(engine.history()[-1], bool)
    row = np.nonzero(plans == j[0])[0]
    if len(row) == 0:
        return
    x = starts[row[0]] & slow & ~current
    if not x.any():
        return
    now = self.statistics.states
    events = self.__dict__.setdefault("_events", [])
    events[:] = [(t, b) for t, b in events if now - t <= 500]
    events.append((now, x))
    shared = np.zeros_like(x)
    for t, b in events:
        n = sum(1 for t2, b2 in events if (b2 & b).any())
        if n >= 3:
            shared |= b
    if not shared.any():
        return
    events.clear()
    self.__dict__["_triggers"] = self.__dict__.get("_triggers", 0) + 1
    if mode == "rewind":
        p = self._lab_planner
        p.steps = max(0, p.steps - 2000)
        return
    lib = engine.library
    for p, n, c in zip(plans, succ, starts):
        if n < self.narrow_after or p not in lib:
            continue
        missing = c & slow & ~current
        if not (missing & shared).any():
            continue
        seq = lib.sequence(int(p)).copy()
        seq[0] |= missing
        weight = lib.weight(int(p))
        copy = lib.add(seq)
        for _ in range(max(0, round(weight - lib.weight(copy)))):
            lib.reinforce(copy)
        try:
            lib.weaken(int(p))
        except KeyError:
            pass
LearnedProjection.after_decision = _cluster_after
LearnedProjection.DEMOTE = 0
LearnedProjection.SPREAD = 0
LearnedProjection.REWIND = 0
LearnedProjection.CLUSTER = ""
SAVED = {k: getattr(LearnedProjection, k) for k in ("SLOW_MIN_SHARE", "SLOW_MIN_INTERVALS", "DEMOTE", "SPREAD", "REWIND", "CLUSTER")}

def one(variant, seed):
    rule, attrs = VARIANTS[variant]
    for k, v in SAVED.items():
        setattr(LearnedProjection, k, attrs.get(k, v))
    opts = (("learned_context", {**LEARNED_CONTEXT, **rule}),) if rule else ()
    job = reach.Job("default", seed, reach.Protocol.paper(), record_paths=False, agent_options=opts)
    r = reach.run_job(job)
    return r["goals_per_block"]

if __name__ == "__main__":
    variants = sys.argv[1].split(",")
    seeds = [int(s) for s in sys.argv[2].split(",")]
    out = sys.argv[3]
    with open(out, "a") as f:
        for seed in seeds:
            for v in variants:
                t = time.time()
                g = one(v, seed)
                f.write(json.dumps({"variant": v, "seed": seed, "goals": g}) + "\n")
                f.flush()
