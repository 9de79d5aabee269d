"""The sixteenth round's screen (docs/agent.md, "Sixteenth round"; the rule: CRITERION.md): the
default agent on the arm protocol with one change per variant (lab patches of
LearnedProjection; nothing here is in the library):
- the named diagnostics and noslow: the `exclude` mask passed to
  bc.BitStatistics.learn_from_goal_history;
- xlabel, disjoint*, xcond*, blame*, gxcond*, gblame*: the same step done in Python, so that each
  new tail is labelled with the condition (slow bits) of its own first state; xlabel adds nothing
  and gives the default's blocks exactly.

    python screen.py default,rel 0,1,2 out.jsonl    # variants, seeds, output (appended)
    python ../round15/analyse.py out.jsonl          # the rule's table against "default"

Each line of the output: {"variant", "seed", "goals": goals per 1000-iteration block (20)}.
The look_*.py scripts are the looks at learned signals the addenda name (statistics of one run).
"""
import json, sys
import numpy as np
import becca_cpp as bc
from becca_cpp.agent import LEARNED_CONTEXT, LearnedProjection
from becca_cpp.experiments import reach

LAYOUT = {g["name"]: (g["start"], g["stop"]) for g in bc.ArmWorld(0).layout()}
RELATIVE = ("target_radial_error", "target_angular_error", "target_angular_error_fine")


def allowed(*groups):
    """A function (projection, n_bits) -> exclude mask that keeps only the named groups."""
    def mask(projection):
        keep = np.zeros(projection.command_mask.size, bool)
        for g in groups:
            keep[slice(*LAYOUT[g])] = True
        return ~keep
    return mask


def no_slow(projection):
    return np.asarray(projection.statistics.slow_bits(projection.SLOW_MIN_INTERVALS, projection.SLOW_MIN_SHARE), bool)


VARIANTS = {
    "default": None,
    "rel": allowed(*RELATIVE),
    "reljoint": allowed(*RELATIVE, "shoulder_coarse", "elbow_coarse"),
    "joint": allowed("shoulder_coarse", "elbow_coarse", "shoulder_fine", "elbow_fine"),
    "noslow": no_slow,
    "radial": allowed("target_radial_error"),
    "angular": allowed("target_angular_error", "target_angular_error_fine"),
    "relvel": allowed(*RELATIVE, "shoulder_velocity", "elbow_velocity"),
}
XCONDS = {"xcond20": (20, 0.5), "xlabel": (10**9, 0.0)}  # variant -> (min_judgements, share)
BLAME = {"blame20", "gblame30", "gblame30_w1", "gblame30_full"}
GROUPED = {"gxcond30", "gblame30", "gblame30_w1", "gblame30_full"}
FULL = {"gblame30_full", "credit_full", "credit_full_w1"}  # copies projected anew from the whole first state
FRESH = {"gblame30_w1"}  # the copies start at the library's initial weight
XCONDS.update({"blame20": (20, 0.5), "gxcond30": (30, 0.5), "gblame30": (30, 0.5), "gblame30_w1": (30, 0.5),
               "gblame30_full": (30, 0.5)})
CREDIT = {"credit", "credit_full", "credit_full_w1"}
CREDIT_MIN = 100
BLAME |= {"credit_full", "credit_full_w1"}
GROUPED |= CREDIT
FRESH |= {"credit_full_w1"}
XCONDS.update({name: (30, 1.0) for name in CREDIT})
SWITCH = {"switch", "switch_w", "cswitch_w", "cswitch_w1"}
CSWITCH = {"cswitch_w", "cswitch_w1"}  # the cluster trigger, blame accumulated over the change, passes repeated
FULL |= SWITCH
XCONDS.update({name: (10**9, 0.0) for name in SWITCH})  # (the Python path; nothing excluded by xcond)
LOO = {"loo"}  # leave-one-group-out contexts per tail (from step 1000, once groups can be found)
XCONDS.update({name: (10**9, 0.0) for name in LOO})
DISJOINT = {"disjoint1": 1, "disjoint2": 2}  # variant -> further disjoint contexts per tail
XCONDS.update({name: (10**9, 0.0) for name in DISJOINT})  # (the Python path; nothing excluded)
VARIANTS.update({name: None for name in XCONDS})
VARIANT = None
EXTRA = None  # the current variant's exclude function
XCOND = None  # (min_judgements, share) of the cross-condition rule, or None


# --- xcond: bits whose plans fail when used under another condition are left out of contexts.
# A condition is the slow bits of a state (bc.BitStatistics.slow_bits, as the narrowing's); a
# tail's condition is that of the history's last state before the goal; a followed direct plan
# is judged "across conditions" when the state it was started from has another condition. For
# every bit of such a plan's context the cross judgements and their successes are counted; a bit
# with at least min_judgements of them whose success rate (Laplace) is below share x the rate of
# all cross judgements is excluded from the contexts of later tails.
def _lab(self):
    d = self.__dict__
    if "_x" not in d:
        n = self.command_mask.size
        d["_x"] = {"slow": np.zeros(n, bool), "slow_at": -1, "t": 0, "stored": {}, "started": {},
                   "xn": np.zeros(n), "xs": np.zeros(n), "Xn": 0, "Xs": 0, "max_id": -1}
    return d["_x"]


def _slow(self, x):
    if x["t"] - x["slow_at"] >= 100:
        x["slow"] = np.asarray(self.statistics.slow_bits(self.SLOW_MIN_INTERVALS, self.SLOW_MIN_SHARE), bool)
        x["slow_at"] = x["t"]
    return x["slow"]


def xcond_exclude(self):
    x = _lab(self)
    if VARIANT in GROUPED:
        return group_exclude(self, x)
    min_n, share = XCOND
    rate = (x["Xs"] + 1) / (x["Xn"] + 2)
    bits = (x["xn"] >= min_n) & ((x["xs"] + 1) / (x["xn"] + 2) < share * rate)
    return bits


# --- the grouped variants: the cross judgements are pooled over each bit's one-hot group, found
# from the agent's bit-pair counts (bc.CoActivation.one_hot_group, the counts the coarse recording
# view keeps); a group is blamed when at least min_judgements cross judgements had a context with
# one of its bits and their success rate is below share x the rate of the cross judgements
# without it.
import becca_cpp.agent as _agent_module
COUNTS = {}
_orig_coarse_init = _agent_module.CoarseRecordingView.__init__
def _coarse_init(self, *a, **k):
    _orig_coarse_init(self, *a, **k)
    COUNTS["current"] = self.counts
_agent_module.CoarseRecordingView.__init__ = _coarse_init


def _group_of(x, bit, command_mask):
    groups = x.setdefault("groups", {})
    g = groups.get(bit)
    if g is None or x["t"] - g[1] >= 2000:
        mask = np.asarray(COUNTS["current"].one_hot_group(int(bit), command_mask, 100_000), bool)
        if not mask.any():
            mask = np.zeros(command_mask.size, bool); mask[bit] = True
        g = (int(np.flatnonzero(mask)[0]), x["t"], mask)
        groups[bit] = g
    return g


def _count_group(self, x, ctx, success):
    seen = set()
    gn, gs, gm = x.setdefault("gn", {}), x.setdefault("gs", {}), x.setdefault("gm", {})
    for bit in np.flatnonzero(ctx):
        key, _, mask = _group_of(x, int(bit), self.command_mask)
        if key in seen:
            continue
        seen.add(key)
        gn[key] = gn.get(key, 0) + 1; gs[key] = gs.get(key, 0) + success; gm[key] = mask


def credit_exclude(self, x):
    """credit: once there are CREDIT_MIN cross judgements, the contexts keep only the groups
    whose plans did at least as well across conditions as the plans without them (at least
    min_judgements each); nothing is excluded before, or when no group qualifies."""
    min_n, _ = XCOND
    out = np.zeros(self.command_mask.size, bool)
    if x["Xn"] < CREDIT_MIN:
        return out
    keep = np.zeros(self.command_mask.size, bool)
    for key, n in x.get("gn", {}).items():
        if n < min_n or x["Xn"] - n < min_n:
            continue
        s = x["gs"][key]
        if (s + 1) / (n + 2) >= (x["Xs"] - s + 1) / (x["Xn"] - n + 2):
            keep |= x["gm"][key]
    if not (keep & ~self.command_mask).any():
        return out
    return ~keep


def group_exclude(self, x):
    if VARIANT in CREDIT:
        return credit_exclude(self, x)
    min_n, share = XCOND
    out = np.zeros(self.command_mask.size, bool)
    for key, n in x.get("gn", {}).items():
        if n < min_n:
            continue
        s = x["gs"][key]
        with_rate = (s + 1) / (n + 2)
        without = (x["Xs"] - s + 1) / (x["Xn"] - n + 2)
        if with_rate < share * without:
            out |= x["gm"][key]
    return out


# --- switch: after a condition never seen before (once two are known), the next SWITCH_N cross
# judgements are pooled by one-hot group; the groups whose plans did worse than the plans without
# them are blamed, and every labelled tail whose context holds a blamed bit gets a copy projected
# anew from its whole first state without the blamed groups, at the library's initial weight
# (switch_w: at the original's weight). Once per change.
SWITCH_N = 60


def _cluster_trigger(self, engine, x):
    """cswitch: round 15's cluster trigger. A narrowing's missing slow bits are noted; when 3
    narrowings within 500 steps share one, the condition has changed: the counting starts."""
    j = engine.last_judgement
    if j is None:
        return
    st = self.narrowing.get_state()
    plans, starts = np.asarray(st["plans"]), np.asarray(st["starts"], bool)
    row = np.nonzero(plans == j[0])[0]
    if len(row) == 0:
        return
    slow = np.asarray(self.statistics.slow_bits(self.SLOW_MIN_INTERVALS, self.SLOW_MIN_SHARE), bool)
    missing = starts[row[0]] & slow & ~np.asarray(engine.history()[-1], bool)
    if not missing.any():
        return
    now = x["t"]
    events = x.setdefault("events", [])
    events[:] = [(t, b) for t, b in events if now - t <= 500]
    events.append((now, missing))
    if not any(sum(1 for _, b2 in events if (b2 & b).any()) >= 3 for _, b in events):
        return
    events.clear()
    x["since"] = {"n": 0, "s": 0, "gn": {}, "gs": {}, "gm": {}}
    x["switches"] = x.get("switches", 0) + 1
    x.setdefault("switch_at", []).append(now)


def _switch_count(self, engine, x, ctx, success):
    w = x["since"]
    w["n"] += 1; w["s"] += success
    seen = set()
    for bit in np.flatnonzero(ctx):
        key, _, mask = _group_of(x, int(bit), self.command_mask)
        if key in seen:
            continue
        seen.add(key)
        w["gn"][key] = w["gn"].get(key, 0) + 1; w["gs"][key] = w["gs"].get(key, 0) + success; w["gm"][key] = mask
    if w["n"] < w.get("next", SWITCH_N):
        return
    blamed = np.zeros(self.command_mask.size, bool)
    for key, n in w["gn"].items():
        if n < 10 or w["n"] - n < 10:
            continue
        sk = w["gs"][key]
        if (sk + 1) / (n + 2) < (w["s"] - sk + 1) / (w["n"] - n + 2):
            blamed |= w["gm"][key]
    if VARIANT in CSWITCH:
        # keep counting; judge again at twice as many judgements, and copy only when the blamed
        # set has grown since the last pass
        w["next"] = 2 * w.get("next", SWITCH_N)
        if w["next"] > (SWITCH_N if VARIANT == "cswitch_w1" else 16 * SWITCH_N):
            x["since"] = None
        grown = (blamed & ~w.get("blamed", np.zeros_like(blamed))).any()
        w["blamed"] = w.get("blamed", np.zeros_like(blamed)) | blamed
        x.setdefault("switch_blamed", []).append(blamed.copy())
        if not grown:
            return
    else:
        x["since"] = None
        x.setdefault("switch_blamed", []).append(blamed.copy())
    if not blamed.any():
        return
    lib = engine.library
    rule = self.rule
    copies = {}
    for pid, label in list(x["stored"].items()):
        if pid not in lib:
            del x["stored"][pid]
            continue
        seq = np.array(lib.sequence(pid), bool, copy=True)
        if not (seq[0] & blamed).any():
            continue
        full = x.get("first", {}).get(pid)
        if full is None:
            continue
        ctx2 = np.asarray(self.statistics.project(full, rule["min_frequency"], rule["min_recurrence"], rule["min_lift"],
                                                  self.command_mask | blamed, rule["by_lift"],
                                                  rule.get("max_frequency", 1.0)), bool)
        if not ctx2.any() or np.array_equal(ctx2, seq[0]):
            continue
        seq[0] = ctx2
        weight = lib.weight(pid)
        before = len(lib)
        copy = lib.add(seq)
        if len(lib) > before:
            if VARIANT in ("switch_w", "cswitch_w", "cswitch_w1"):
                for _ in range(max(0, round(weight - lib.weight(copy)))):
                    lib.reinforce(copy)
            copies[int(copy)] = label
    x["stored"].update(copies)
    x["copies"] = x.get("copies", 0) + len(copies)


_orig_before = LearnedProjection.before_observe
def _before_observe(self, state):
    _orig_before(self, state)
    if XCOND is not None:
        _lab(self)["t"] += 1
LearnedProjection.before_observe = _before_observe

_orig_decision = LearnedProjection.after_decision
def _after_decision(self, engine, decision, kind):
    before = self.narrowing.narrowed if self.narrowing is not None else 0
    _orig_decision(self, engine, decision, kind)
    if XCOND is None:
        return
    x = _lab(self)
    if VARIANT in CSWITCH and self.narrowing is not None and self.narrowing.narrowed > before:
        _cluster_trigger(self, engine, x)
    slow = _slow(self, x)
    j = engine.last_judgement
    if j is not None and j[0] in x["started"]:
        cond, ctx, stored = x["started"].pop(j[0])
        if cond != stored:
            x["xn"] += ctx; x["xs"] += ctx * bool(j[1]); x["Xn"] += 1; x["Xs"] += bool(j[1])
            if VARIANT in GROUPED:
                _count_group(self, x, ctx, bool(j[1]))
            if VARIANT in SWITCH and x.get("since") is not None:
                _switch_count(self, engine, x, ctx, bool(j[1]))
            if VARIANT in BLAME:
                _blame_pass(self, engine, x)
    if VARIANT in SWITCH and VARIANT not in CSWITCH and slow.any():
        cond_now = np.packbits(np.asarray(engine.history()[-1], bool) & slow).tobytes()
        seen = x.setdefault("conditions", set())
        if cond_now not in seen:
            if len(seen) >= 2:  # a condition never seen before, after the first ones: a change
                x["since"] = {"n": 0, "s": 0, "gn": {}, "gs": {}, "gm": {}}
                x["switches"] = x.get("switches", 0) + 1
            seen.add(cond_now)
    if kind == "follow" and decision.plan in x["stored"]:
        state = np.asarray(engine.history()[-1], bool)
        cond = np.packbits(state & slow).tobytes()
        ctx = np.asarray(engine.library.sequence(int(decision.plan))[0], bool)
        x["started"][decision.plan] = (cond, ctx, x["stored"][decision.plan])
LearnedProjection.after_decision = _after_decision


def _blame_pass(self, engine, x):
    """blame: when the blamed set has grown (at most once per 100 steps), copy every labelled
    plan whose context holds a blamed bit with those bits dropped (label and weight kept)."""
    blamed = xcond_exclude(self)
    done = x.setdefault("blamed_done", np.zeros_like(blamed))
    if not (blamed & ~done).any() or x["t"] - x.get("last_pass", -10**9) < 100:
        return
    x["blamed_done"] = done | blamed
    x["last_pass"] = x["t"]
    x["passes"] = x.get("passes", 0) + 1
    lib = engine.library
    copies = {}
    for pid, label in list(x["stored"].items()):
        if pid not in lib:
            del x["stored"][pid]
            continue
        seq = np.array(lib.sequence(pid), bool, copy=True)
        if not (seq[0] & blamed).any():
            continue
        if VARIANT in FULL:
            # a context projected anew from the plan's whole first state, without the blamed bits
            full = x.get("first", {}).get(pid)
            if full is None:
                continue
            rule = self.rule
            ctx = np.asarray(self.statistics.project(full, rule["min_frequency"], rule["min_recurrence"],
                                                     rule["min_lift"], self.command_mask | blamed, rule["by_lift"],
                                                     rule.get("max_frequency", 1.0)), bool)
        else:
            ctx = seq[0] & ~blamed
        if not ctx.any() or np.array_equal(ctx, seq[0]):
            continue
        seq[0] = ctx
        weight = lib.weight(pid)
        before = len(lib)
        copy = lib.add(seq)
        if len(lib) > before:
            if VARIANT not in FRESH:
                for _ in range(max(0, round(weight - lib.weight(copy)))):
                    lib.reinforce(copy)
            copies[int(copy)] = label
    x["stored"].update(copies)
    x["copies"] = x.get("copies", 0) + len(copies)


def _after_observe(self, engine, event):
    if event != "stored" and event != "success":
        return 0
    rule = self.rule
    exclude = self.command_mask if EXTRA is None else (self.command_mask | EXTRA(self))
    if XCOND is None:
        return self.statistics.learn_from_goal_history(
            engine, event == "stored" or rule.get("tails_on_success", False), rule["erase_loops"],
            rule["min_frequency"], rule["min_recurrence"], rule["min_lift"], exclude, rule["by_lift"],
            rule.get("max_frequency", 1.0))
    # The same step in Python, so that each new tail is labelled with the condition of its own
    # first state (a history holds the last N states and may start under the previous target).
    x = _lab(self)
    args = (rule["min_frequency"], rule["min_recurrence"], rule["min_lift"], exclude, rule["by_lift"],
            rule.get("max_frequency", 1.0))
    self.statistics.learn_from_goal_history(engine, False, False, *args)  # counts, ends the interval
    if not (event == "stored" or rule.get("tails_on_success", False)):
        return 0
    h = np.asarray(engine.history(), bool)
    if len(h) < 2:
        return 0
    if rule["erase_loops"]:
        h = np.asarray(self.statistics.erase_loops(h, *args), bool)
    slow = _slow(self, x)
    lib = engine.library
    added = 0
    for tail in self.statistics.projected_tails(h, *args):
        first = h[len(h) - len(tail)]
        tails = [tail]
        used = np.asarray(tail[0], bool).copy()
        if VARIANT in LOO and COUNTS.get("current") is not None and COUNTS["current"].states >= 1000:
            # leave-one-group-out: for each one-hot group the first context uses, another
            # context projected from the same first state without that group
            seen = set()
            for bit in np.flatnonzero(tail[0]):
                key, _, mask = _group_of(x, int(bit), self.command_mask)
                if key in seen:
                    continue
                seen.add(key)
                ctx = np.asarray(self.statistics.project(first, args[0], args[1], args[2], exclude | mask,
                                                         args[4], args[5]), bool)
                if ctx.any() and not np.array_equal(ctx, tail[0]):
                    other = np.array(tail, bool, copy=True)
                    other[0] = ctx
                    tails.append(other)
        for _ in range(DISJOINT.get(VARIANT, 0)):
            # another context for the same tail, from the bits no earlier context of it used
            ctx = np.asarray(self.statistics.project(first, args[0], args[1], args[2], exclude | used,
                                                     args[4], args[5]), bool)
            if not ctx.any():
                break
            other = np.array(tail, bool, copy=True)
            other[0] = ctx
            tails.append(other)
            used |= ctx
        for t in tails:
            before = len(lib)
            i = lib.add(t)
            added += 1
            if len(lib) > before and i not in x["stored"]:
                x["stored"][int(i)] = np.packbits(first & slow).tobytes()
                if VARIANT in FULL:
                    x.setdefault("first", {})[int(i)] = first.copy()
    return added


LearnedProjection.after_observe = _after_observe


def one(variant, seed):
    global EXTRA, XCOND, VARIANT
    VARIANT = variant
    EXTRA = VARIANTS[variant]
    XCOND = XCONDS.get(variant)
    if XCOND is not None:
        EXTRA = xcond_exclude
    job = reach.Job("default", seed, reach.Protocol.paper(), record_paths=False)
    return reach.run_job(job)["goals_per_block"]


if __name__ == "__main__":
    variants = sys.argv[1].split(",")
    seeds = [int(s) for s in sys.argv[2].split(",")]
    with open(sys.argv[3], "a") as f:
        for seed in seeds:
            for v in variants:
                f.write(json.dumps({"variant": v, "seed": seed, "goals": one(v, seed)}) + "\n")
                f.flush()
