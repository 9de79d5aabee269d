"""Running a sweep: tune on the tuning seeds, test on the held-out seeds, one table.

1. **Tuning phase**: every configuration of every ``[[tune]]`` agent on every tuning seed
   (with, in the same batch, the baselines on the test seeds: they need no choice).
2. **Selection**: per tuned agent, the configuration with the best criterion on the tuning
   seeds (:class:`.spec.Criterion`).
3. **Test phase**: the chosen configurations on the test seeds.

Then, from the job files: ``results.parquet`` (or ``results.csv``; :mod:`becca_cpp.results.table`),
``summary.json`` and the figures ``fig_tune.png`` and ``fig_test.png``. Jobs that have a file are not run again.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence

import numpy as np

from .._files import atomic_write_text
from .._optional import lab_import, require_lab
from ..results.folders import check_target
from ..results.table import LEADING_COLUMNS, job_table_rows, write_table
from .backends import open_backend
from .figures import sweep_figures
from .jobs import JobStore, SweepJob, job_key
from .kinds import get_kind
from .spec import SweepSpec, config_id

__all__ = ["SweepError", "report", "run_sweep", "table_rows", "job_table_rows", "write_table", "LEADING_COLUMNS"]

class SweepError(RuntimeError):
    """A sweep that ran but could not finish (jobs failed, a criterion found no rows)."""


@dataclass(frozen=True)
class _Entry:
    """One job as the sweep uses it: the job, and under which label and phase it counts."""

    job: SweepJob
    phase: str       # "tune" or "test"
    label: str
    config: str      # config_id(parameters)


def _entries(spec: SweepSpec, label: str, agent: str, parameters: dict, seeds: Sequence[int], phase: str) -> List[_Entry]:
    kind = get_kind(spec.experiment)
    out = []
    for seed in seeds:
        key = job_key(spec.experiment, kind.version, spec.options, agent, parameters, seed)
        config = {"agent": agent, "parameters": dict(parameters), "options": dict(spec.options)}
        out.append(_Entry(SweepJob(key, spec.experiment, kind.run, config, int(seed)), phase, label, config_id(parameters)))
    return out


def _run_entries(entries: List[_Entry], store: JobStore, backend, progress: bool, log: Callable, what: str) -> dict:
    """Runs the entries' jobs that have no file yet; returns counts."""
    jobs = store.pending([e.job for e in entries])
    unique = len({e.job.key for e in entries})
    bad = {job.key: store.rejected[job.key] for job in jobs if job.key in store.rejected}
    log(f"becca sweep: {what}: {unique} job(s), {unique - len(jobs)} already done, {len(jobs)} to run"
        + (f" ({len(bad)} of them again: their job files failed the checks)" if bad else ""))
    for key, reason in bad.items():
        log(f"becca sweep: job file {store.path(key)} is not trusted and its job is run again: {reason}")
    if not jobs:
        return {"jobs": unique, "ran": 0, "bad_files": bad}
    bar = None
    if progress:
        tqdm = lab_import("tqdm", "becca sweep's progress bar (without it: --quiet)").tqdm
        bar = tqdm(total=len(jobs), unit="job", desc=f"becca sweep {what}", file=sys.stderr, mininterval=0.5)

    def on_result(job: SweepJob, result: dict) -> None:
        store.save(job, result)
        if bar is not None:
            bar.update(1)

    try:
        failures = backend.run(jobs, on_result)
    finally:
        if bar is not None:
            bar.close()
    if failures:
        job, error = failures[0]
        raise SweepError(f"{len(failures)} job(s) failed (the others are saved; rerun to retry the failed ones); "
                         f"first: {job.config['agent']} {job.config['parameters'] or ''} seed {job.seed}: {error}")
    return {"jobs": unique, "ran": len(jobs), "bad_files": bad}


def _job_rows(store: JobStore, job: SweepJob) -> List[dict]:
    data = store.load(job.key, job)
    if data is None:
        reason = store.rejected.get(job.key, "missing")
        raise SweepError(f"job file {store.path(job.key)} cannot be used ({reason}); rerun the sweep")
    return data["rows"]


def _score(rows: List[dict], criterion) -> float:
    """The criterion's per-seed score: the mean of the metric over the chosen blocks."""
    chosen = [r.get(criterion.metric) for r in rows
              if criterion.first <= r["block"] and (criterion.last is None or r["block"] <= criterion.last)]
    values = [float(v) for v in chosen if isinstance(v, (int, float)) and not isinstance(v, bool) and not math.isnan(v)]
    return float(np.mean(values)) if values else math.nan


def _stats(scores: Sequence[float]) -> dict:
    x = np.array([s for s in scores if not math.isnan(s)], dtype=float)
    n = int(x.size)
    mean = float(x.mean()) if n else None
    se = float(x.std(ddof=1) / math.sqrt(n)) if n > 1 else None
    return {"mean": None if mean is None else round(mean, 4), "se": None if se is None else round(se, 4), "n": n}


def _better(a: float, b: float, mode: str) -> bool:
    if math.isnan(a):
        return False
    if math.isnan(b):
        return True
    return a > b if mode == "max" else a < b


def check_sweep_folder(out) -> Path:
    """``out`` as a Path if a sweep may write into it (see :func:`run_sweep`), else ValueError
    or FileExistsError saying why."""
    path = check_target(out, "sweep-results")
    if path.is_dir() and any(path.iterdir()) and not (path / "jobs").is_dir():
        raise FileExistsError(f"the output folder {str(out)!r} is not empty and holds no earlier sweep (no jobs/ "
                              "folder); choose a new folder")
    return path


def run_sweep(spec: SweepSpec, out, backend: str = "local", workers: Optional[int] = None,
              address: Optional[str] = None, figures: bool = True, progress: bool = True,
              log: Callable = lambda message: print(message, file=sys.stderr)) -> dict:
    """Runs (or resumes) the sweep into the folder ``out``; returns the summary dict.

    ``out`` must be a new or empty folder, or an earlier sweep's (it holds ``jobs/``): its job
    files are reused. Its summary.json is removed first, so that the folder never shows the
    summary of another run beside this run's spec.toml (an interrupted run leaves none)."""
    out = check_sweep_folder(out)
    require_lab("becca sweep", (("matplotlib",) if figures else ()) + (("tqdm",) if progress else ()))
    out.mkdir(parents=True, exist_ok=True)
    store = JobStore(out)
    (out / "summary.json").unlink(missing_ok=True)
    if spec.source is not None:
        atomic_write_text(out / "spec.toml", spec.source)
    started = time.perf_counter()
    tune_entries: Dict[str, List[List[_Entry]]] = {}
    for t in spec.tuned:
        tune_entries[t.label] = [_entries(spec, t.label, t.agent, p, spec.tune_seeds, "tune") for p in t.configurations]
    baseline_entries = [e for b in spec.baselines for e in _entries(spec, b, b, {}, spec.test_seeds, "test")]
    first_batch = [e for groups in tune_entries.values() for g in groups for e in g] + baseline_entries
    runner = open_backend(backend, workers, address)
    counts = []
    try:
        log(f"becca sweep: {spec.experiment} on {runner.describe()} -> {out}")
        counts.append(_run_entries(first_batch, store, runner, progress, log, "tuning phase"))
        tuning, chosen_entries = {}, []
        for t in spec.tuned:
            configurations = []
            best: Any = None  # (score, parameters) of the best configuration so far
            for parameters, group in zip(t.configurations, tune_entries[t.label]):
                per_seed = {e.job.seed: _score(_job_rows(store, e.job), spec.criterion) for e in group}
                stats = _stats(list(per_seed.values()))
                score = math.nan if stats["mean"] is None else float(np.mean([s for s in per_seed.values() if not math.isnan(s)]))
                configurations.append({"config": config_id(parameters), "parameters": parameters,
                                       "score": None if math.isnan(score) else round(score, 4), "se": stats["se"],
                                       "n": stats["n"], "per_seed": {str(k): _round(v) for k, v in per_seed.items()}})
                if best is None or _better(score, best[0], spec.criterion.mode):
                    best = (score, parameters)
            if math.isnan(best[0]):
                raise SweepError(f"select: no configuration of {t.label!r} has a value of {spec.criterion.metric!r} "
                                 f"in blocks {spec.criterion.to_dict()['blocks']} (check select.blocks and select.metric)")
            tuning[t.label] = {"agent": t.agent, "search": t.search, "configurations": configurations,
                               "chosen": {"config": config_id(best[1]), "parameters": best[1], "score": round(best[0], 4)}}
            chosen_entries += _entries(spec, t.label, t.agent, best[1], spec.test_seeds, "test")
        if chosen_entries:
            counts.append(_run_entries(chosen_entries, store, runner, progress, log, "test phase"))
        description = runner.describe()
    except KeyboardInterrupt:
        done = len(list(store.folder.glob("*.json")))
        log(f"becca sweep: interrupted; {done} finished job file(s) in {store.folder}; "
            "run the same command again to resume")
        raise
    finally:
        runner.close()

    all_entries = first_batch + chosen_entries
    bad_files = {key: reason for c in counts for key, reason in c["bad_files"].items()}
    rows = table_rows(spec, all_entries, store)
    table_file = write_table(rows, out)
    test = {}
    for label in spec.labels():
        group = [e for e in all_entries if e.phase == "test" and e.label == label]
        per_seed = {e.job.seed: _score(_job_rows(store, e.job), spec.criterion) for e in group}
        blocks = _per_block_mean([_job_rows(store, e.job) for e in group], spec.criterion.metric)
        test[label] = {"agent": group[0].job.config["agent"], "tuned": label in tuning,
                       "config": group[0].config, "parameters": group[0].job.config["parameters"],
                       **_stats(list(per_seed.values())),
                       "per_seed": {str(k): _round(v) for k, v in per_seed.items()},
                       "per_block_mean": blocks}
    summary = {
        "experiment": spec.experiment, "description": spec.description, "options": spec.options,
        "criterion": spec.criterion.to_dict(),
        "seeds": {"tune": list(spec.tune_seeds), "test": list(spec.test_seeds)},
        "seed_rule": "a job's numbers depend only on (experiment, options, agent, parameters, seed): the world "
                     "of seed k is seeded with k, the agent's own seed is derived from (k, agent) by the "
                     "experiment (numpy SeedSequence), on any backend",
        "backend": description,
        "wall_seconds": round(time.perf_counter() - started, 2),
        "jobs": {"total": len({e.job.key for e in all_entries}), "run_now": sum(c["ran"] for c in counts),
                 "rows": len(rows), "bad_files_run_again": len(bad_files)},
        # job files found but not trusted (checksum, inputs, blocks; docs/sweeps.md): key -> why
        "bad_job_files": bad_files,
        "tuning": tuning,
        "test": test,
        "test_statistic": f"per seed, the criterion's score ({spec.criterion.metric}, blocks "
                          f"{spec.criterion.to_dict()['blocks']}); mean, standard error (SD / sqrt n) and n over the test seeds",
        "out": str(out),
        "files": {"table": table_file, "summary": "summary.json", "jobs": "jobs/"},
    }
    if figures:
        summary["files"].update(sweep_figures(rows, spec, tuning, out))
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    return summary


def _round(value: float):
    return None if math.isnan(value) else round(value, 4)


def _per_block_mean(jobs_rows: List[List[dict]], metric: str) -> Dict[str, float]:
    by_block: Dict[int, List[float]] = {}
    for rows in jobs_rows:
        for r in rows:
            v = r.get(metric)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                by_block.setdefault(r["block"], []).append(float(v))
    return {str(b): round(float(np.mean(v)), 4) for b, v in sorted(by_block.items())}


def table_rows(spec: SweepSpec, entries: Sequence[_Entry], store: JobStore) -> List[dict]:
    """The long table: one row per (entry, block), every parameter and option a column."""
    parameter_names = sorted({name for e in entries for name in e.job.config["parameters"]})
    option_names = sorted(spec.options)
    rows: List[dict] = []
    seen = set()
    for e in entries:
        ident = (e.phase, e.label, e.job.key)
        if ident in seen:  # the same job listed twice under one label: count it once
            continue
        seen.add(ident)
        data = store.load(e.job.key, e.job)
        if data is None:
            _job_rows(store, e.job)  # raises SweepError
            continue
        rows += job_table_rows(spec.experiment, e.phase, e.label, e.job.config["agent"], e.config, e.job.seed,
                               e.job.config["parameters"], parameter_names, spec.options, option_names,
                               data["rows"], data.get("seconds"), e.job.key)
    return rows


def report(summary: dict) -> str:
    """A short plain-text account of a sweep's summary: the choices and the test phase."""
    c = summary["criterion"]
    lines = [f"becca sweep: {summary['experiment']}, criterion {c['mode']} mean {c['metric']} over blocks "
             f"{c['blocks']}; {summary['jobs']['total']} jobs ({summary['jobs']['run_now']} run now"
             + (f", {summary['jobs']['bad_files_run_again']} of them because their job files failed the checks"
                if summary["jobs"].get("bad_files_run_again") else "") + "), "
             f"{summary['wall_seconds']:.1f} s wall on {summary['backend']}"]
    for label, t in summary["tuning"].items():
        chosen = t["chosen"]
        lines.append(f"  tuning {label}: {len(t['configurations'])} configuration(s) on {len(summary['seeds']['tune'])} "
                     f"seed(s); chosen {chosen['parameters']} (score {chosen['score']})")
    lines.append(f"  test phase, {len(summary['seeds']['test'])} held-out seed(s), mean +- SE (n):")
    for label, t in summary["test"].items():
        se = "n/a" if t["se"] is None else f"{t['se']:.3f}"
        mean = "n/a" if t["mean"] is None else f"{t['mean']:.3f}"
        lines.append(f"    {label}{' (tuned)' if t['tuned'] else ''}: {mean} +- {se} ({t['n']})")
    lines.append(f"Files in {summary['out']}: " + ", ".join(summary["files"].values()))
    return "\n".join(lines)
