"""The worlds suite's tuning variants (:mod:`.worlds`; docs/agent.md, "The default agent").

Each variant is the keyword arguments of ``bc.Agent.for_world(world, preset="paper", **params)``
(``"preset"`` in them overrides the preset); the registry (:mod:`.agents`, experiment
``"worlds"``) makes one agent entry of each.
"""

from __future__ import annotations

from typing import Dict

__all__ = ["VARIANTS"]

# The third round's learned projection (LEARNED_CONTEXT before the fourth round added max_frequency).
_ROUND3_CONTEXT = {"min_frequency": 0.0, "min_recurrence": 0.001, "min_lift": 0.0, "by_lift": True,
                   "tails_on_success": True, "erase_loops": True}

# Tuning variants (docs/agent.md, "The default agent"): for_world(preset="paper", **params).
# A variant with "preset": "learned" is relative to today's preset; the ones of the third and fourth
# rounds pin what the preset has changed since, so they still run the agents measured then.
VARIANTS: Dict[str, dict] = {
    "recchain": {"record": True, "chains": True, "chain_cache": True},
    "loops_rec001": {"learned_context": {"min_recurrence": 0.001, "erase_loops": True}, "max_length": 16},
    "loops_all": {"learned_context": {"erase_loops": True}, "max_length": 16},
    "loops_all_replan": {"learned_context": {"erase_loops": True}, "max_length": 16, "replan": True},
    "all_replan": {"learned_context": {}, "max_length": 16, "replan": True},
    # tails also after a followed plan's success (the history then holds the way to the plan)
    "all_s": {"learned_context": {"tails_on_success": True}, "max_length": 16},
    "loops_all_s": {"learned_context": {"tails_on_success": True, "erase_loops": True}, "max_length": 16},
    "loops_all_replan_s": {"learned_context": {"tails_on_success": True, "erase_loops": True}, "max_length": 16,
                           "replan": True},
    "all_replan_s": {"learned_context": {"tails_on_success": True}, "max_length": 16, "replan": True},
    "lift1_rec001_s": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.0, "tails_on_success": True},
                       "max_length": 16},
    "lead_s": {"learned_context": {"min_frequency": 0.1, "tails_on_success": True}, "max_length": 16},
    "rec001_s_lr": {"learned_context": {"min_recurrence": 0.001, "tails_on_success": True, "erase_loops": True},
                    "max_length": 16, "replan": True},
    "lift1_rec001_s_lr": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.0, "tails_on_success": True,
                                              "erase_loops": True}, "max_length": 16, "replan": True},
    "rec01_s_lr": {"learned_context": {"min_recurrence": 0.01, "tails_on_success": True, "erase_loops": True},
                   "max_length": 16, "replan": True},
    "liftorder_rec001_s_lr": {"learned_context": {"min_recurrence": 0.001, "by_lift": True, "tails_on_success": True,
                                                  "erase_loops": True}, "max_length": 16, "replan": True},
    "liftorder_rec0001_s_lr": {"learned_context": {"min_recurrence": 0.0001, "by_lift": True,
                                                   "tails_on_success": True, "erase_loops": True},
                               "max_length": 16, "replan": True},
    # after the final tables: the default plus continual recording (windows up to 5) and chains
    "learned_chains": {"preset": "learned", "record": True, "max_window": 5, "chains": True, "chain_cache": True},
    # the same with the chain search's exponential back-off (Planner chain_backoff)
    "learned_chains_bo16": {"preset": "learned", "record": True, "max_window": 5, "chains": True, "chain_cache": True,
                            "chain_backoff": 16},
    # third round (issue 14's screen, docs/agent.md): the default with a lower long-run exploration
    **{f"learned_end{name}": {"preset": "learned", "learned_context": _ROUND3_CONTEXT, "weaken_factor": 0.5,
                              "coarse_record_view": None,
                              "exploration": {"start": 0.3, "end": end, "half_life": 2000.0}}
       for name, end in (("0", 0.0), ("002", 0.02), ("001", 0.01))},
    # fourth round (issue 14's transfer screen, docs/agent.md): the learned projection also leaves out the bits
    # seen in more than a fraction of the states (learned_context's max_frequency)
    **{f"learned_maxf{str(f).replace('.', '')}": {"preset": "learned", "weaken_factor": 0.5, "coarse_record_view": None,
                                                  "learned_context": {**_ROUND3_CONTEXT, "max_frequency": f}}
       for f in (0.5, 0.6, 0.7, 0.8, 0.85, 0.9)},
    # ... and a failed plan's weight multiplied by 0.1 instead of 0.5: the default since the fourth round
    "learned_maxf08_w01": {"preset": "learned", "weaken_factor": 0.1, "coarse_record_view": None,
                           "learned_context": {**_ROUND3_CONTEXT, "max_frequency": 0.8}},
    # fifth round (issue 13's arm novel goals, docs/agent.md): continual recording over the coarse view learned
    # from co-activation counts (coarse_record_view), min_support 30 / 10
    **{f"learned_coarse{m}": {"preset": "learned", "weaken_factor": 0.1,
                              "learned_context": {**_ROUND3_CONTEXT, "max_frequency": 0.8},
                              "coarse_record_view": {"min_support": m, "max_frequency": 0.8, "first_update": 1000,
                                                     "require_cover": True, "only_if_refined": False}}
       for m in (10, 30)},
    # round 5c (speed, docs/agent.md): at most one chain search per k steps (Planner chain_interval)
    **{f"learned_ci{k}": {"preset": "learned", "chain_interval": k, "coarse_record_view": None} for k in (10, 30, 100)},
    # round 5e: the view set only when it leaves out a bit; with / without the cover condition (i: the default since)
    **{f"learned_coarse30{tag}": {"preset": "learned", "weaken_factor": 0.1,
                                  "learned_context": {**_ROUND3_CONTEXT, "max_frequency": 0.8},
                                  "coarse_record_view": {"min_support": 30, "max_frequency": 0.8, "first_update": 1000,
                                                         "require_cover": cover, "only_if_refined": True}}
       for tag, cover in (("r", True), ("i", False))},
    # ninth round (speed, docs/agent.md): the chain search's work budget (Planner work_budget; 40k is the
    # default's since; rounds 9a/9b measured these names with the unit before it counted query reads)
    **{f"learned_wb{k}k": {"preset": "learned", "work_budget": k * 1000} for k in (20, 40, 80)},
    "learned_chains_bo64": {"preset": "learned", "record": True, "max_window": 5, "chains": True, "chain_cache": True,
                            "chain_backoff": 64},
    "lift1_rec01_s_lr": {"learned_context": {"min_recurrence": 0.01, "min_lift": 1.0, "tails_on_success": True,
                                             "erase_loops": True}, "max_length": 16, "replan": True},
    "lead": {"learned_context": {"min_frequency": 0.1}, "max_length": 16},
    "rec01": {"learned_context": {"min_recurrence": 0.01}, "max_length": 16},
    "rec001": {"learned_context": {"min_recurrence": 0.001}, "max_length": 16},
    "lift1_rec01": {"learned_context": {"min_recurrence": 0.01, "min_lift": 1.0}, "max_length": 16},
    "lift1_rec001": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.0}, "max_length": 16},
    "lift15_rec001": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.5}, "max_length": 16},
    "all16": {"learned_context": {}, "max_length": 16},
}
