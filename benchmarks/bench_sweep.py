"""What a sweep costs: scheduler overhead, result size, memory per worker, wall time vs workers.

    python benchmarks/bench_sweep.py [--trivial 300] [--reach-jobs 8] [--reach-scale 0.05]

Prints (docs/benchmarks.md, "Sweeps"):

1. Scheduler overhead per job on a local Ray (and, for comparison, the local process pool):
   wall time per job of ``--trivial`` jobs that do nothing but return 20 rows, with 1 and 2
   workers, measured through the sweep's own backends (so it includes the driver's work:
   collecting the result and writing the job file atomically).
2. Result size per job: the job file of a ``becca reach`` job (20 rows, one per block; the
   same at any scale) and its share of results.parquet.
3. Memory per worker: the peak resident set of a Ray worker process, idle (after a trivial
   job) and after a reach job.
4. Wall time of ``--reach-jobs`` reach jobs (at ``--reach-scale``) on a local Ray with 1 and
   2 workers, and a projection to 1,000 jobs of the paper's protocol.

The machine's load average is printed with the figures: other processes share the cores.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_sweep  # noqa: E402  (this file as a module: Ray workers import its kinds by name)

from becca_cpp.sweep import JobStore, LocalBackend, RayBackend, SweepJob, job_key  # noqa: E402
from becca_cpp.sweep import kinds as sweep_kinds  # noqa: E402
from becca_cpp.sweep.runner import write_table  # noqa: E402

BLOCKS = 20  # rows per job: the 20 blocks of the reach protocol


def _maxrss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: kB


def run_trivial(config, seed):
    """A job that does no work: 20 rows of the shape a reach job returns."""
    return [{"block": b, "epoch": "A1", "first_iteration": 0, "goals": seed % 7, "memory": None,
             "explore_fraction": None, "worker_maxrss_mb": round(_maxrss_mb(), 1)} for b in range(1, BLOCKS + 1)]


def run_reach_rss(config, seed):
    """A reach job whose rows also carry the worker's peak resident set (MB)."""
    cpu = time.process_time()
    rows = sweep_kinds.run_reach(config, seed)
    cpu = time.process_time() - cpu
    for r in rows:
        r["worker_maxrss_mb"] = round(_maxrss_mb(), 1)
        r["job_cpu_seconds"] = round(cpu, 4)
    return rows


def _jobs(run, experiment, agent, options, seeds):
    out = []
    for seed in seeds:
        config = {"agent": agent, "parameters": {}, "options": dict(options)}
        out.append(SweepJob(job_key(experiment, "bench", options, agent, {}, seed), experiment, run, config, seed))
    return out


def _time(backend, jobs, folder):
    store = JobStore(folder)
    results = []
    started = time.perf_counter()
    failures = backend.run(jobs, lambda job, result: (store.save(job, result), results.append(result)))
    wall = time.perf_counter() - started
    if failures:
        raise RuntimeError(f"benchmark jobs failed: {failures[0][1]}")
    return wall, results, store


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--trivial", type=int, default=300, help="trivial jobs per measurement (default 300)")
    parser.add_argument("--reach-jobs", type=int, default=8, help="reach jobs per wall-time measurement (default 8)")
    parser.add_argument("--reach-scale", type=float, default=0.05,
                        help="protocol scale of those jobs (default 0.05: 1,000 iterations)")
    parser.add_argument("--full-agent", default="slc",
                        help="agent of the one job run at the paper's full protocol, for the projection and "
                             "the memory figure (default slc, the larger library; 'none' skips it)")
    args = parser.parse_args(argv)
    import ray

    print(f"bench_sweep: python {sys.version.split()[0]}, ray {ray.__version__}, {os.cpu_count()} CPU(s), "
          f"load average {os.getloadavg()[0]:.1f} at start")
    print(f"command: {' '.join([Path(sys.executable).name] + sys.argv)}")
    tmp = Path(tempfile.mkdtemp(prefix="bench_sweep-"))
    trivial = _jobs(bench_sweep.run_trivial, "bench_trivial", "none", {}, range(args.trivial))
    reach_options = {"scale": args.reach_scale}
    reach = _jobs(bench_sweep.run_reach_rss, "bench_reach", "paper", reach_options, range(args.reach_jobs))

    figures = {}
    print("\n1. Scheduler overhead, trivial jobs (wall time / jobs; includes writing each job file)")
    for workers in (1, 2):
        t0 = time.perf_counter()
        backend = RayBackend(workers=workers)
        start_seconds = time.perf_counter() - t0
        _time(backend, trivial[:20], tmp / f"warm{workers}")  # start the worker processes
        wall, results, _ = _time(backend, trivial, tmp / f"trivial{workers}")
        idle_rss = max(r["rows"][0]["worker_maxrss_mb"] for r in results)
        if workers == 2:
            # 4. real jobs on the same session
            wall_reach2, reach_results, store = _time(backend, reach, tmp / "reach2")
            full = None
            if args.full_agent != "none":
                _, full, _ = _time(backend, _jobs(bench_sweep.run_reach_rss, "bench_reach", args.full_agent,
                                                  {"scale": 1.0}, [0]), tmp / "full")
        else:
            wall_reach1, reach_results1, _ = _time(backend, reach, tmp / "reach1")
        backend.close()
        figures[f"ray_{workers}"] = wall / len(trivial)
        print(f"   ray, {workers} CPU(s): {1000 * wall / len(trivial):.2f} ms per job "
              f"({len(trivial)} jobs in {wall:.2f} s); ray.init {start_seconds:.1f} s; idle worker peak RSS {idle_rss:.0f} MB")
    for workers in (1, 2):
        backend = LocalBackend(workers)
        _time(backend, trivial[:20], tmp / f"localwarm{workers}")  # start the worker processes
        wall, _, _ = _time(backend, trivial, tmp / f"local{workers}")
        backend.close()
        print(f"   local pool, {workers} worker(s){' (in this process)' if workers == 1 else ''}: "
              f"{1000 * wall / len(trivial):.2f} ms per job")

    print("\n2. Result size per job (reach: 20 rows, one per block)")
    job_file = store.path(reach[0].key).stat().st_size
    rows = []
    for job in reach:
        for r in store.load(job.key)["rows"]:
            rows.append({"experiment": "reach", "phase": "test", "label": "paper", "agent": "paper", "config": "default",
                         "seed": job.seed, "param_max_length": None, "option_scale": args.reach_scale, **r,
                         "job": job.key})
    (tmp / "table").mkdir()
    write_table(rows, tmp / "table", format="parquet")
    parquet = (tmp / "table" / "results.parquet").stat().st_size
    print(f"   job file: {job_file} bytes; results.parquet: {parquet / len(reach):.0f} bytes per job "
          f"({len(reach)} jobs; compresses better with more)")

    print("\n3. Memory per worker (peak resident set of the Ray worker process)")
    reach_rss = max(r["rows"][-1]["worker_maxrss_mb"] for r in reach_results)
    print(f"   idle (after trivial jobs): {idle_rss:.0f} MB; after a reach job (sl, scale {args.reach_scale}): "
          f"{reach_rss:.0f} MB")
    if full:
        print(f"   after a job of the paper's protocol ({args.full_agent}, 20,000 iterations): "
              f"{full[0]['rows'][-1]['worker_maxrss_mb']:.0f} MB; that job took {full[0]['seconds']:.1f} s wall, "
              f"{full[0]['rows'][0]['job_cpu_seconds']:.1f} s CPU")

    print(f"\n4. Wall time, {args.reach_jobs} reach jobs (sl, scale {args.reach_scale}: "
          f"{int(20000 * args.reach_scale)} iterations each) on a local Ray")
    def mean(values):
        return sum(values) / len(values)

    wall1, wall2 = mean([r["seconds"] for r in reach_results1]), mean([r["seconds"] for r in reach_results])
    cpu1 = mean([r["rows"][0]["job_cpu_seconds"] for r in reach_results1])
    cpu2 = mean([r["rows"][0]["job_cpu_seconds"] for r in reach_results])
    print(f"   1 CPU: {wall_reach1:.1f} s (a job: {wall1:.2f} s wall, {cpu1:.2f} s CPU)")
    print(f"   2 CPUs: {wall_reach2:.1f} s (a job: {wall2:.2f} s wall, {cpu2:.2f} s CPU)")
    print(f"   speed-up {wall_reach1 / wall_reach2:.2f}x (ideal 2x; a job's wall time above its CPU time is "
          f"waiting for a core other processes hold)")
    if full:
        paper_job = full[0]["rows"][0]["job_cpu_seconds"]
        how = f"the CPU time of the {args.full_agent} job of the paper's protocol above"
    else:
        paper_job = min(cpu1, cpu2) / args.reach_scale  # linear in iterations: an extrapolation
        how = f"linear extrapolation from scale {args.reach_scale}"
    print(f"\n   projection, 1,000 jobs of the paper's protocol (20,000 iterations each, "
          f"{paper_job:.0f} s of CPU per job: {how}; one free core per worker):")
    overhead = figures["ray_2"]
    for workers in (1, 2, 8, 32, 128):
        hours = (1000 * paper_job / workers + 1000 * overhead) / 3600
        print(f"     {workers:>3} worker(s): {hours:6.2f} h  (scheduler overhead {1000 * overhead:.0f} s of it)")
    print(f"   results of 1,000 jobs: {1000 * job_file / 1e6:.1f} MB of job files, "
          f"about {1000 * parquet / len(reach) / 1e6:.2f} MB of parquet")
    return 0


if __name__ == "__main__":
    sys.exit(main())
