"""The long results table: one row per (job, block), every parameter and option a column.

``becca sweep`` writes it from its job files (:func:`becca_cpp.sweep.runner.table_rows`),
``becca reach`` and ``becca goals`` from their job records (:func:`run_table`): the same
columns for the same jobs. :func:`write_table` writes ``results.parquet`` (pyarrow installed)
or ``results.csv``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Sequence

from .._files import atomic_path, atomic_write_text
from .jobs import job_key, plain

__all__ = ["LEADING_COLUMNS", "job_table_rows", "run_table", "write_table"]

# The first columns of the table, in this order; then param_<name> (agent parameters),
# option_<name> (experiment options), the job's row columns, job_seconds and job.
LEADING_COLUMNS = ("experiment", "phase", "label", "agent", "config", "seed", "block")


def _cell(value):
    """Lists and dicts become JSON text so that every column holds scalars."""
    return json.dumps(value, sort_keys=True) if isinstance(value, (list, dict)) else value


def job_table_rows(experiment: str, phase: str, label: str, agent: str, config: str, seed: int,
                   parameters: Mapping, parameter_names: Sequence[str], options: Mapping,
                   option_names: Sequence[str], job_rows: Sequence[dict], seconds, key) -> List[dict]:
    """The table rows of one job: its row dicts (each with a ``block``) under the leading
    columns, then ``param_<name>`` and ``option_<name>`` for the given names, the job's own
    columns, ``job_seconds`` and ``job`` (its key)."""
    rows = []
    for r in job_rows:
        row = {"experiment": experiment, "phase": phase, "label": label, "agent": agent,
               "config": config, "seed": seed, "block": r["block"]}
        row.update({f"param_{n}": _cell(parameters.get(n)) for n in parameter_names})
        row.update({f"option_{n}": _cell(options[n]) for n in option_names})
        row.update({k: _cell(v) for k, v in r.items() if k != "block"})
        row["job_seconds"] = seconds
        row["job"] = key
        rows.append(row)
    return rows


def run_table(experiment: str, kind_version: str, records: Sequence[dict],
              rows: Callable[[dict], List[dict]], options: Optional[Mapping]) -> List[dict]:
    """The long table of a ``becca reach`` or ``becca goals`` run, from its job records.

    The same rows and columns a sweep has for the same jobs (``rows(record)``: the kind's own
    record-to-rows function), with ``phase`` "run", ``label`` the agent, ``config`` "default"
    and no ``param_`` columns. The ``option_`` columns and the ``job`` key are those of a sweep
    with ``options`` (the kind's options that give the run's protocol); with ``options`` None
    (a protocol that no options give: built by hand, not by ``--scale``/``--block``) there are
    no ``option_`` columns and ``job`` is empty."""
    table = []
    for r in records:
        key = None if options is None else job_key(experiment, kind_version, options, r["agent"], {}, r["seed"])
        job_rows = [{str(k): plain(v) for k, v in row.items()} for row in rows(r)]
        table += job_table_rows(experiment, "run", r["agent"], r["agent"], "default", int(r["seed"]), {}, (),
                                options or {}, sorted(options or {}), job_rows, round(float(r["seconds"]), 4), key)
    return table


def _columns(rows: List[dict]) -> List[str]:
    columns: Dict[str, None] = {}
    for r in rows:
        for k in r:
            columns.setdefault(k, None)
    return list(columns)


def write_table(rows: List[dict], out: Path, format: Optional[str] = None) -> str:
    """Writes ``results.parquet`` (pyarrow installed) or ``results.csv``; returns the name."""
    columns = _columns(rows)
    if format is None:
        try:
            import pyarrow  # noqa: F401
            format = "parquet"
        except ImportError:
            format = "csv"
    if format == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq
        arrays = {}
        for c in columns:
            values = [r.get(c) for r in rows]
            present = [v for v in values if v is not None]
            if present and all(isinstance(v, bool) for v in present):
                kind = pa.bool_()
            elif present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
                kind = pa.int64()
            elif present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
                kind = pa.float64()
                values = [None if v is None else float(v) for v in values]
            else:
                kind = pa.string()
                values = [None if v is None else (v if isinstance(v, str) else json.dumps(v)) for v in values]
            arrays[c] = pa.array(values, type=kind)
        table = pa.table(arrays)
        with atomic_path(out / "results.parquet") as tmp:
            pq.write_table(table, tmp)
        return "results.parquet"
    import csv
    import io
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: ("" if v is None else v) for k, v in r.items()})
    atomic_write_text(out / "results.csv", text.getvalue())
    return "results.csv"
