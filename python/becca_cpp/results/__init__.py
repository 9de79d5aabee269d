"""The lab's lowest layer: what every experiment and the sweep share.

- :mod:`.folders`: output folders (a run never mixes with another, never looks complete
  before it is);
- :mod:`.pool`: running an experiment's jobs in this process or in worker processes;
- :mod:`.kinds`: :class:`~.kinds.ExperimentKind`, what a sweep needs to know about an
  experiment, and the registry of kinds;
- :mod:`.jobs`: a job's key (a hash of its inputs);
- :mod:`.table`: the long results table (``results.csv`` / ``results.parquet``).

The layers: ``results`` < ``experiments`` (each experiment owns its kind and its rows) <
``sweep`` < ``cli``; a module imports only from its own layer or the ones below
(tests/python/package/test_import_layers.py checks it).
"""
