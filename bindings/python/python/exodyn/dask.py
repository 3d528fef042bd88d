"""Whole studies on a Dask cluster: ``run_study(manifest, client)``.

Each trial of the study manifest (the STUDY.toml of ``exodyn batch``) is one Dask task that
analyses it into ``output/trials/SUBJECT/STEM/`` as ``exodyn batch`` does (a crash-consistent
output set; a trial whose committed outputs have its current inputs is skipped, so a rerun
resumes); when every task is done, the study's tables, group statistics and report are made
from the committed sets (``exodyn batch merge``) into ``output/study/``. The table is the same
bytes as a local ``exodyn batch`` run's. Workers need the ``exodyn`` package and the study's
files (a shared file system); nothing but paths and short strings travels between them.

    from dask.distributed import Client, LocalCluster
    import exodyn.dask
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1) as c, Client(c) as client:
        summary = exodyn.dask.run_study("study.toml", client, "out")
    summary["folder"]   # out/study: study.csv, errors.csv, group_curves.csv, report.html, ...
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Dict, Optional, Tuple, Union

from . import _exodyn

_Path = Union[str, "os.PathLike[str]"]


def _run_trial(manifest: str, trial: str, output: str) -> Tuple[str, int]:
    """One task: the trial's outcome (``done``, ``skipped``, ``failed: …``) and the worker's pid."""
    return _exodyn.study_run_trial(manifest, trial, output), os.getpid()


def run_study(manifest: _Path, client: Any, output: Optional[_Path] = None) -> Dict[str, Any]:
    """Runs every trial of ``manifest`` as a task on the Dask ``client`` into ``output``
    (default: ``<manifest's folder>/<manifest's stem>_out``), then merges the study's tables.

    Returns the merge's summary (``trials``, ``ok``, ``failed``: list of ``{"trial", "error"}``,
    ``rows`` of the study table, ``folder``: the tables' folder) with ``outcomes`` (trial id →
    ``done``/``skipped``/``failed: …``) and ``workers`` (trial id → the worker process's pid).
    A failed trial is in ``failed`` and ``errors.csv``; the others finish. Raises
    ``ExodynError`` when the manifest is refused or an output cannot be written.
    """
    manifest = os.fspath(Path(manifest).resolve())
    if output is None:
        m = Path(manifest)
        output = m.parent / f"{m.stem}_out"
    output = os.fspath(Path(output).resolve())
    trials = _exodyn.study_trials(manifest)
    n = len(trials)
    futures = client.map(_run_trial, [manifest] * n, trials, [output] * n, pure=False)
    results = client.gather(futures)
    summary = dict(_exodyn.study_merge(manifest, [output], output))
    summary["outcomes"] = {t: r[0] for t, r in zip(trials, results)}
    summary["workers"] = {t: r[1] for t, r in zip(trials, results)}
    return summary
