"""The sixteenth round's screen (docs/agent.md, "Sixteenth round"; the rule: CRITERION.md): the
default agent on the arm protocol with one change per variant, the `exclude` mask its learned
projection passes to bc.BitStatistics.learn_from_goal_history (a lab patch of
LearnedProjection.after_observe; nothing here is in the library).

    python screen.py default,rel 0,1,2 out.jsonl    # variants, seeds, output (appended)
    python ../round15/analyse.py out.jsonl          # the rule's table against "default"

Each line of the output: {"variant", "seed", "goals": goals per 1000-iteration block (20)}.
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
EXTRA = None  # the current variant's exclude function


def _after_observe(self, engine, event):
    if event != "stored" and event != "success":
        return 0
    rule = self.rule
    exclude = self.command_mask if EXTRA is None else (self.command_mask | EXTRA(self))
    return self.statistics.learn_from_goal_history(
        engine, event == "stored" or rule.get("tails_on_success", False), rule["erase_loops"],
        rule["min_frequency"], rule["min_recurrence"], rule["min_lift"], exclude, rule["by_lift"],
        rule.get("max_frequency", 1.0))


LearnedProjection.after_observe = _after_observe


def one(variant, seed):
    global EXTRA
    EXTRA = VARIANTS[variant]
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
