"""The ``becca`` command (also ``python -m becca_cpp``).

Subcommands:

- ``becca reach``: the paper's reaching experiment (Sec. II.D, Fig. 4) with its baselines;
  see :mod:`becca_cpp.experiments.reach`.
- ``becca goals``: goals never rewarded (a joint configuration, a hand region, a new target)
  after a learning period on the arm; see :mod:`becca_cpp.experiments.goals`.
- ``becca sweep``: seeds x agents x parameters from a sweep file, tuned on tuning seeds and
  tested on held-out ones, on a process pool or Ray; see :mod:`becca_cpp.sweep`.
- ``becca bench-gym``: the standard Gymnasium tasks at 10^5 steps against tabular Q-learning,
  DQN and PPO; see :mod:`becca_cpp.experiments.bench_gym`.

Each subcommand is an ``add_<name>_parser(subparsers)`` function that registers its options
and a ``run`` callable; adding a command means adding one such function to ``SUBCOMMANDS``
(make its parser with :func:`add_command`, so option abbreviations stay off: ``--seed`` is
an error, not a prefix of ``--seeds``).
Bad arguments exit with status 2 and a message (argparse); an error during the run exits 1;
Ctrl-C exits 130 and SIGTERM 143, both after ending the worker processes and removing the
run's partial output.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from typing import List, Optional

__all__ = ["main", "build_parser"]


def _number(convert, accept, expected: str):
    """An argparse type: ``convert(text)``, refused unless ``accept(value)``."""
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
        if not accept(value):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text}")
        return value
    return parse


# Bounds of the options (sane ranges, so a typo is an error message, not a traceback or a
# run of days). Seeds: ArmWorld takes a 64-bit unsigned seed.
MAX_SEED = 2**64 - 1
MAX_SEEDS = 1000          # seeds per run; each costs one job per agent
MAX_WORKERS = 256
# --scale: at least 0.001, so a block (1000 * scale iterations in `becca reach`) and a goal
# phase (2000 * scale in `becca goals`) are at least one iteration; at most 100 (2,000,000
# iterations per seed and agent in `becca reach`).
MIN_SCALE = 0.001
MAX_SCALE = 100.0

_positive_int = _number(int, lambda v: v >= 1, "a positive integer")
_seed_count = _number(int, lambda v: 1 <= v <= MAX_SEEDS, f"an integer from 1 to {MAX_SEEDS}")
_first_seed = _number(int, lambda v: 0 <= v <= MAX_SEED, "an integer from 0 to 2**64 - 1")
_workers = _number(int, lambda v: 1 <= v <= MAX_WORKERS, f"an integer from 1 to {MAX_WORKERS}")
_scale = _number(float, lambda v: MIN_SCALE <= v <= MAX_SCALE,
                 f"a number from {MIN_SCALE} (blocks of one iteration) to {MAX_SCALE:g}")


def _folder(text: str) -> str:
    """An argparse type: a non-empty folder path."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a folder name, got an empty path")
    return text


def add_command(subparsers, name: str, **kwargs) -> argparse.ArgumentParser:
    """A subcommand's parser, with option abbreviations turned off."""
    return subparsers.add_parser(name, allow_abbrev=False, **kwargs)


def _add_output_options(p, default: str) -> None:
    p.add_argument("--out", type=_folder, default=default, metavar="DIR",
                   help=f"output folder (default ./{default}); it must not exist or be empty. The run "
                        "writes into a hidden folder beside it and renames it to DIR when every file "
                        "is written, so an interrupted run leaves nothing that looks complete")
    p.add_argument("--force", action="store_true",
                   help="replace DIR if it holds an earlier becca run (its summary.json); without "
                        "--force a non-empty DIR is refused")


def _registry():
    from .experiments import agents
    return agents


# The agent names come from the agent registry (becca_cpp.experiments.agents). Deep RL agents
# (stable-baselines3) are accepted by name, never in the default set or in "all", because they
# need the optional "rl" extra (torch, stable-baselines3, gymnasium).
REACH_AGENTS = _registry().agent_names("reach", default_only=True)
REACH_RL_AGENTS = _registry().agent_names("reach", family="rl")
GOALS_AGENTS = _registry().agent_names("goals", default_only=True)
GOALS_RL_AGENTS = _registry().agent_names("goals", family="rl")


def _names_from(known, what: str, all_names=None, renamed=None):
    """An argparse type: a comma-separated list of names from ``known``, or "all" (= ``all_names``,
    default ``known``). A former name in ``renamed`` (old -> new) is refused naming the new one."""
    all_names = tuple(known if all_names is None else all_names)
    renamed = renamed or {}

    def parse(text: str) -> List[str]:
        names = [t.strip() for t in text.split(",") if t.strip()]
        if not names:
            raise argparse.ArgumentTypeError(f"expected at least one {what} name")
        if names == ["all"]:
            return list(all_names)
        bad = [n for n in names if n not in known]
        if bad and bad[0] in renamed:
            raise argparse.ArgumentTypeError(f"{what} {bad[0]!r} is now named {renamed[bad[0]]!r}")
        if bad:
            raise argparse.ArgumentTypeError(
                f"unknown {what} {bad[0]!r}; choose from {', '.join(known)}, all, or a comma-separated list")
        return list(dict.fromkeys(names))
    return parse


def _agent_names(all_agents, extra_agents=()):
    """An argparse type: a comma-separated list of agent names (or "all" = ``all_agents``);
    ``extra_agents`` are accepted by name but not part of "all"."""
    known = tuple(all_agents) + tuple(extra_agents)
    renamed = {old: new for experiment in ("reach", "goals")
               for old, new in _registry().RENAMED.get(experiment, {}).items() if new in known}
    return _names_from(known, "agent", all_agents, renamed)


_agent_list = _agent_names(REACH_AGENTS, REACH_RL_AGENTS)


def add_reach_parser(subparsers) -> None:
    p = add_command(
        subparsers, "reach", help="the paper's reaching experiment (Fig. 4) with baselines",
        description="Run the reaching experiment of Rohrer's S-Learning paper (Sec. II.D): "
                    "10,000 iterations of subtask A, 5,000 of subtask B, 5,000 of A again, "
                    "counting goals reached per 1000-iteration block, for several seeds in "
                    "parallel. One agent instance per seed learns through all three epochs. "
                    "Writes results.csv (the long table of becca sweep: one row per agent, seed and "
                    "block), per-block goal counts (goals_per_block.csv, a view of it), a JSON summary "
                    "with the claim checks "
                    "(one-sided paired t-tests over seeds, with p and n; no verdict below 5 seeds), "
                    "the saved S-Learning engines and the figures (PNG) into --out.",
        epilog="Agents: " + _registry().describe("reach") + ". "
               "Example: becca reach --scale 0.1 --seeds 2 (a quick look; 5 or more seeds for claim "
               "verdicts). Measured run times: docs/benchmarks.md, \"Run times\".")
    p.add_argument("--agent", type=_agent_list, default=list(REACH_AGENTS), metavar="NAME[,NAME]",
                   help=f"which agents to run: {', '.join(REACH_AGENTS + REACH_RL_AGENTS)}, a "
                        f"comma-separated list, or all (default: all = {', '.join(REACH_AGENTS)}, so "
                        f"S-Learning and its baselines share one Fig. 4; {', '.join(REACH_RL_AGENTS)} need "
                        "the rl extra). "
                        "Every agent costs about the same (the arm simulation dominates), so the run "
                        "time grows with agents x seeds; measured run times: docs/benchmarks.md, "
                        "\"Run times\"")
    p.add_argument("--seeds", type=_seed_count, default=10, metavar="N",
                   help=f"number of independent seeds, 1 to {MAX_SEEDS} (default 10); seed k is "
                        "ArmWorld(seed=k). Claim verdicts need at least 5 seeds")
    p.add_argument("--first-seed", type=_first_seed, default=0, metavar="K",
                   help="seeds are K, K+1, ..., K+N-1 (default 0; K+N-1 at most 2**64 - 1)")
    _add_output_options(p, "reach-results")
    p.add_argument("--scale", type=_scale, default=1.0, metavar="S",
                   help=f"multiply every epoch's length by S, {MIN_SCALE} to {MAX_SCALE:g}, e.g. 0.1 for a "
                        "quick look (default 1.0: the paper's protocol); without --block the block "
                        "shrinks with it (1000 * S iterations), keeping 10 + 5 + 5 blocks")
    p.add_argument("--block", type=_positive_int, default=None, metavar="N",
                   help="iterations per block (default 1000 * scale); every epoch must be a multiple of it")
    from .experiments import protocols
    p.add_argument("--protocol", choices=protocols.protocol_names(), default="paper", metavar="NAME",
                   help="which targets in which order: " + protocols.describe() + " (default paper); "
                        "--scale and --block apply to every epoch")
    p.add_argument("--workers", type=_workers, default=None, metavar="N",
                   help=f"worker processes, at most {MAX_WORKERS} (default: the number of CPUs); "
                        "1 runs in this process")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no report")
    p.set_defaults(run=_run_reach, parser=p)


def _run_reach(args, argv) -> int:
    from .experiments import reach

    try:
        protocol = reach.Protocol.named(args.protocol, scale=args.scale, block=args.block)
    except ValueError as error:
        args.parser.error(str(error))
    _check_common(args)
    if any(a in REACH_RL_AGENTS for a in args.agent):
        from .experiments.deep_rl import missing_requirements
        missing = missing_requirements()
        if missing:
            args.parser.error(missing)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    workers = args.workers or os.cpu_count() or 1
    if not args.quiet:
        print(f"becca reach: {', '.join(args.agent)} x {len(seeds)} seed(s), "
              f"{' / '.join(f'{e.name} {e.iterations}' for e in protocol.epochs)} iterations, "
              f"block {protocol.block}, {workers} worker(s) -> {args.out}", file=sys.stderr)
    summary = reach.run_experiment(args.agent, seeds, args.out, protocol, workers=workers,
                                   progress=not args.quiet, figures=not args.no_figures,
                                   command_line=["becca"] + list(argv), force=args.force)
    if not args.quiet:
        print(reach.report(summary))
    return 0


def _check_common(args) -> None:
    """Checks shared by the experiment commands, before anything runs (exit 2 on failure)."""
    from .results.folders import check_output_folder

    if args.first_seed + args.seeds - 1 > MAX_SEED:
        args.parser.error(f"--first-seed {args.first_seed} with --seeds {args.seeds} goes past the largest "
                          "seed, 2**64 - 1")
    try:
        check_output_folder(args.out, force=args.force)
    except (ValueError, OSError) as error:
        args.parser.error(f"--out: {error}")


def add_goals_parser(subparsers) -> None:
    p = add_command(
        subparsers, "goals", help="novel goals (never rewarded) after a learning period on the arm",
        description="After a learning period on the arm (the reaching task, or free motor babbling), "
                    "present goals the agent was never rewarded for: three joint configurations, three "
                    "hand regions, two target positions never used. Measures iterations to the first "
                    "reach and goals per 1000 iterations for each goal. Writes results.csv (the long table "
                    "of becca sweep: one row per agent, seed and goal), novel_goals.csv (a view of it), "
                    "summary.json and fig_novel_goals.png into --out.",
        epilog="Agents: " + _registry().describe("goals") + ". Default protocol: 5,000 learning iterations, "
               "up to 2,000 per goal; measured run times: docs/benchmarks.md, \"Run times\". "
               "Example: becca goals --scale 0.1 --seeds 2")
    p.add_argument("--agent", type=_agent_names(GOALS_AGENTS, GOALS_RL_AGENTS), default=list(GOALS_AGENTS),
                   metavar="NAME[,NAME]",
                   help=f"{', '.join(GOALS_AGENTS + GOALS_RL_AGENTS)}, a comma-separated list, or all (default: "
                        f"all = the first {len(GOALS_AGENTS)}; {', '.join(GOALS_RL_AGENTS)} needs the rl extra)")
    p.add_argument("--seeds", type=_seed_count, default=5, metavar="N",
                   help=f"number of seeds, 1 to {MAX_SEEDS} (default 5); seed k is ArmWorld(seed=k)")
    p.add_argument("--first-seed", type=_first_seed, default=0, metavar="K",
                   help="seeds are K, ..., K+N-1 (default 0; K+N-1 at most 2**64 - 1)")
    _add_output_options(p, "goals-results")
    p.add_argument("--scale", type=_scale, default=1.0, metavar="S",
                   help=f"multiply the learning period (5,000) and each goal phase (2,000) by S, {MIN_SCALE} "
                        f"to {MAX_SCALE:g} (default 1.0)")
    p.add_argument("--learning", choices=("reach", "babble"), default="reach",
                   help="learning period: the reaching task (subtask A) or free motor babbling (default reach)")
    p.add_argument("--workers", type=_workers, default=None, metavar="N",
                   help=f"worker processes, at most {MAX_WORKERS} (default: the number of CPUs); "
                        "1 runs in this process")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figure")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no report")
    p.set_defaults(run=_run_goals, parser=p)


def _run_goals(args, argv) -> int:
    from .experiments import goals

    protocol = goals.GoalsProtocol.scaled(args.scale, args.learning)
    _check_common(args)
    if any(a in GOALS_RL_AGENTS for a in args.agent):
        from .experiments.deep_rl import missing_requirements
        missing = missing_requirements()
        if missing:
            args.parser.error(missing)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    workers = args.workers or os.cpu_count() or 1
    if not args.quiet:
        print(f"becca goals: {', '.join(args.agent)} x {len(seeds)} seed(s), learning {protocol.learning_iterations} "
              f"iterations ({protocol.learning}), {len(goals.NOVEL_GOALS)} goals x up to {protocol.goal_iterations}, "
              f"{workers} worker(s) -> {args.out}", file=sys.stderr)
    summary = goals.run_goals_experiment(args.agent, seeds, args.out, protocol, workers=workers,
                                         figures=not args.no_figures, command_line=["becca"] + list(argv),
                                         progress=not args.quiet, force=args.force)
    if not args.quiet:
        print(goals.report(summary))
    return 0


def add_sweep_parser(subparsers) -> None:
    p = add_command(
        subparsers, "sweep", help="seeds x agents x parameters: tune, then test on held-out seeds (local or Ray)",
        description="Run the sweep described by a TOML sweep file (docs/sweeps.md): the tuning phase "
                    "runs every configuration of the tuned agents on the tuning seeds and picks the best "
                    "by the file's criterion; the test phase runs the chosen configurations and the "
                    "baselines on the held-out seeds. Writes results.parquet (results.csv without "
                    "pyarrow; one row per agent, configuration, seed and block), summary.json, "
                    "fig_tune.png, fig_test.png and one file per finished job under DIR/jobs/. Rerunning "
                    "the same command skips the finished jobs, so an interrupted sweep resumes.",
        epilog="Example: becca sweep examples/sweeps/small.toml --out small-sweep (about a minute on 2 cores).")
    p.add_argument("spec", metavar="SPEC", help="the sweep file (TOML)")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local: a process pool on this machine (default); ray: Ray tasks, on a local Ray "
                        "started for the run or on the cluster at --address (pip install \".[ray]\" from the checkout)")
    p.add_argument("--out", default="sweep-results", metavar="DIR",
                   help="output folder, created if needed (default ./sweep-results)")
    p.add_argument("--address", default=None, metavar="ADDR",
                   help="with --backend ray: the address of an existing Ray cluster (e.g. auto or host:6379)")
    p.add_argument("--workers", type=_positive_int, default=None, metavar="N",
                   help="local: worker processes, 1 runs in this process; ray: CPUs of the local Ray "
                        "started for the run (default: the number of CPUs)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress and no report")
    p.set_defaults(run=_run_sweep, parser=p)


def _run_sweep(args, argv) -> int:
    from . import sweep

    if args.address and args.backend != "ray":
        args.parser.error("--address is for --backend ray")
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        args.parser.error(f"--out {args.out!r} exists and is not a folder")
    try:
        spec = sweep.load_spec(args.spec)
    except sweep.SpecError as error:
        print(f"becca sweep: error: {error}", file=sys.stderr)
        return 2
    log = (lambda message: None) if args.quiet else (lambda message: print(message, file=sys.stderr))
    try:
        summary = sweep.run_sweep(spec, args.out, backend=args.backend, workers=args.workers, address=args.address,
                                  figures=not args.no_figures, progress=not args.quiet, log=log)
    except (sweep.SweepError, ImportError) as error:
        print(f"becca sweep: error: {error}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(sweep.report(summary))
    return 0


def add_bench_gym_parser(subparsers) -> None:
    from .experiments import bench_gym

    p = add_command(
        subparsers, "bench-gym", help="the standard Gymnasium tasks at 10^5 steps against Q-learning, DQN, PPO",
        description="Run the default S-Learning agent, tabular Q-learning on the signed reward, random actions "
                    "and (with --agents) stable-baselines3 DQN and PPO on the standard Gymnasium tasks, each "
                    "for the same budget of environment steps; report the return per episode over the last 10%% "
                    "of the budget and the steps to the task's threshold (docs/lab/runs/bench-gym/README.md).",
        epilog="Example: becca bench-gym --tasks cartpole,frozenlake --seeds 2 --budget 20000")
    p.add_argument("--tasks", type=_names_from(tuple(bench_gym.TASKS), "task"), default=list(bench_gym.TASKS),
                   metavar="LIST", help=f"comma-separated tasks or all (default all: {', '.join(bench_gym.TASKS)})")
    p.add_argument("--agents", type=_names_from(bench_gym.AGENTS, "agent"), default=["default", "qlearning", "random"],
                   metavar="LIST", help=f"comma-separated agents or all ({', '.join(bench_gym.AGENTS)}; default "
                                        "default,qlearning,random; the deep-RL agents need the rl extra and run "
                                        "on the tasks they are peers for: dqn and ppo, sac and td3 on reacher)")
    p.add_argument("--seeds", type=_seed_count, default=10, metavar="N", help="seeds per agent (default 10)")
    p.add_argument("--deep-seeds", type=_seed_count, default=5, metavar="N",
                   help="seeds for dqn and ppo, the first N of the seeds (default 5)")
    p.add_argument("--first-seed", type=_first_seed, default=10, metavar="S",
                   help="first seed (default 10: the seeds no tuning saw)")
    p.add_argument("--budget", type=_positive_int, default=bench_gym.BUDGET, metavar="STEPS",
                   help=f"environment steps per run (default {bench_gym.BUDGET:,})")
    p.add_argument("--workers", type=_workers, default=2, metavar="N", help="worker processes (default 2)")
    _add_output_options(p, "bench-gym-results")
    p.set_defaults(run=_run_bench_gym, parser=p)


def _run_bench_gym(args, argv) -> int:
    import json

    from .experiments import bench_gym
    from .results.folders import staged_output_folder
    from .results.pool import run_jobs

    if any(a in bench_gym.DEEP_AGENTS for a in args.agents):
        from .experiments.deep_rl import missing_requirements
        missing = missing_requirements()
        if missing:
            raise ImportError(missing)
    seeds = [args.first_seed + i for i in range(args.seeds)]
    # A deep-RL agent runs on the tasks it is a peer for (DQN and PPO; SAC and TD3 on Reacher).
    jobs = [(t, a, s, args.budget) for t in args.tasks for a in args.agents
            if a not in bench_gym.DEEP_AGENTS or a in bench_gym.TASKS[t].peers
            for s in (seeds[:args.deep_seeds] if a in bench_gym.DEEP_AGENTS else seeds)]
    with staged_output_folder(args.out, args.force) as folder:
        records = run_jobs(bench_gym.run_job, jobs, args.workers, 0, "bench-gym", progress=False, nice=10,
                           on_result=lambda r: print(f"  {r['task']} {r['agent']} {r['seed']}: "
                                                     f"{r['seconds']:.1f} s", file=sys.stderr))
        summary = bench_gym.summarize(records)
        text = bench_gym.table(summary, args.agents)
        (folder / "records.json").write_text(json.dumps(records))
        (folder / "summary.json").write_text(json.dumps(
            {"experiment": "bench-gym", "command": "becca " + " ".join(argv), "budget": args.budget,
             "seeds": seeds, "deep_seeds": seeds[:args.deep_seeds], "summary": summary}, indent=1))
        (folder / "table.md").write_text(text + "\n")
    print(text)
    print(f"command: becca {' '.join(argv)}")
    return 0


SUBCOMMANDS = (add_reach_parser, add_goals_parser, add_sweep_parser, add_bench_gym_parser)


def build_parser() -> argparse.ArgumentParser:
    """The ``becca`` argument parser, one subcommand per entry of ``SUBCOMMANDS``."""
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="becca", description="becca-cpp: S-Learning (Rohrer) experiments and tools.", allow_abbrev=False)
    parser.add_argument("--version", action="version", version=f"becca-cpp {__version__}")
    subparsers = parser.add_subparsers(title="commands", dest="command", metavar="COMMAND")
    subparsers.required = True
    for add in SUBCOMMANDS:
        add(subparsers)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of the ``becca`` console script; returns the exit status."""
    program = argv is None  # the becca command itself, not a call from Python
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    previous = _handle_sigterm()
    try:
        return args.run(args, argv)
    except KeyboardInterrupt:
        if program:  # a second Ctrl-C must not cut the clean-up short (exit 130, not by the signal)
            _ignore_sigint()
        print(f"becca {args.command}: interrupted; worker processes ended, {_left_behind(args.command)}",
              file=sys.stderr)
        return 130
    except Terminated:
        print(f"becca {args.command}: terminated (SIGTERM); worker processes ended, {_left_behind(args.command)}",
              file=sys.stderr)
        return 128 + signal.SIGTERM
    except (ValueError, OSError, ImportError) as error:  # ImportError: a missing extra, named with its install
        print(f"becca {args.command}: error: {error}", file=sys.stderr)
        return 1
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if program:
            # The run is over and the process exits with its status: a Ctrl-C from here on
            # (in the interpreter's exit, which joins the pool's threads) would end it by the
            # signal instead, with a traceback.
            _ignore_sigint()


def _ignore_sigint() -> None:
    import threading
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _left_behind(command: str) -> str:
    """What an interrupted run leaves: a sweep keeps its finished jobs to resume from."""
    if command == "sweep":
        return "finished job files kept (run the same command again to resume)"
    return "partial output removed"


class Terminated(BaseException):
    """SIGTERM arrived: unwinds the run like Ctrl-C does (workers ended, partial output removed)."""


def _on_sigterm(signum, frame):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # one clean-up, even if SIGTERM comes again
    raise Terminated()


def _handle_sigterm():
    """Turn SIGTERM into :class:`Terminated` while a command runs (main thread only)."""
    import threading
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _on_sigterm)


if __name__ == "__main__":
    sys.exit(main())
