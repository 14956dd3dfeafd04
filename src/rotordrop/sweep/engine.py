"""Run a study's cases: serially, on a local process pool (default) or on a Dask cluster.

The parent process owns the record: a case counts as finished once its row file is written,
so killing the parent at any moment loses only the cases in flight, and ``resume`` recomputes
none of the finished ones. Run files are written by the worker (on a cluster, into a folder
all workers share; use ``write_runs=False`` otherwise).
"""

from __future__ import annotations

import functools
import multiprocessing as mp
import os
import sys
import time
from collections import Counter, deque
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from ..config import Config, force_windows
from . import store
from .runner import init_worker, lost_row, run_case, warm
from .spec import Case, SweepSpec, expand

Row = dict[str, Any]


@dataclass
class SweepResult:
    """What a study produced: the table (one row per finished case) and the counts."""

    table: pd.DataFrame
    out_dir: Path | None
    n_cases: int
    n_run: int
    n_skipped: int
    n_failed: int
    wall_time_s: float

    def __repr__(self) -> str:
        return (f"SweepResult({self.n_cases} cases: {self.n_run} run, {self.n_skipped} resumed, "
                f"{self.n_failed} failed, {self.wall_time_s:.1f} s)")


def default_workers() -> int:
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:
        return max(os.cpu_count() or 1, 1)


def _mp_context():
    # fork is fastest (the parent's compiled kernels are inherited); spawn elsewhere.
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    return mp.get_context(method)


def _run_serial(cases: list[Case], call: Callable[[Case], Row], on_row: Callable[[Row], None]) -> None:
    for c in cases:
        on_row(call(c))


def _terminate(pool: ProcessPoolExecutor) -> None:
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)


def _run_pool(cases: list[Case], call: Callable[[Case], Row], on_row: Callable[[Row], None],
              workers: int) -> None:
    """At most ``workers`` cases in flight, longest first.

    When a worker dies, every case in flight on that pool fails alike, so none of them is
    charged yet: each is run again alone on a pool of its own, where a death can only be its
    own. A case whose own worker died twice is recorded as ``worker_lost``; the innocent ones
    simply finish."""
    pending = deque(cases)
    suspects: deque[Case] = deque()
    attempts: Counter[int] = Counter()
    ctx = _mp_context()
    while pending or suspects:
        alone = bool(suspects)
        queue = suspects if alone else pending
        size = 1 if alone else workers
        pool = ProcessPoolExecutor(size, mp_context=ctx, initializer=init_worker)
        inflight: dict[Any, Case] = {}
        broken = False
        clean = False
        try:
            while (queue and not broken) or inflight:
                while queue and not broken and len(inflight) < size:
                    c = queue.popleft()
                    try:
                        inflight[pool.submit(call, c)] = c
                    except BrokenProcessPool:
                        # A worker died after the last result came in: this case never ran,
                        # so it goes back uncharged; those in flight say which died.
                        queue.appendleft(c)
                        broken = True
                done, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
                for f in done:
                    c = inflight.pop(f)
                    try:
                        row = f.result()
                    except BrokenProcessPool:
                        broken = True
                        if not alone:
                            suspects.append(c)
                            continue
                        attempts[c.index] += 1
                        if attempts[c.index] >= 2:
                            on_row(lost_row(c, "its own worker process died twice"))
                        else:
                            suspects.appendleft(c)
                        continue
                    on_row(row)
            clean = True
        finally:
            if not clean:
                _terminate(pool)
            pool.shutdown(wait=clean, cancel_futures=True)


def _run_dask(cases: list[Case], call: Callable[[Case], Row], on_row: Callable[[Row], None],
              client: Any) -> None:
    from distributed import as_completed

    client.run(warm)
    futures = {}
    for c in cases:
        f = client.submit(call, c, key=f"rotordrop-case-{c.index}-{c.case_id}", pure=False,
                          retries=1, priority=c.expected_cost)
        futures[f.key] = (f, c)
    lost: list[Case] = []
    try:
        for f in as_completed([f for f, _ in futures.values()]):
            c = futures[f.key][1]
            try:
                row = f.result()
            except Exception as exc:  # KilledWorker and friends: recorded, the study goes on
                if exc.__class__.__name__ == "KilledWorker":
                    # It may only have waited on a worker that another case killed: run it
                    # again alone below, as the process pool does.
                    lost.append(c)
                    continue
                row = lost_row(c, f"{exc.__class__.__name__}: {exc}")
            on_row(row)
        # One at a time: a case that kills its worker now is the one that does it.
        for c in lost:
            f = client.submit(call, c, key=f"rotordrop-case-{c.index}-{c.case_id}-alone",
                              pure=False, retries=0)
            futures[f.key] = (f, c)
            try:
                row = f.result()
            except Exception as exc:
                row = lost_row(c, f"{exc.__class__.__name__}: {exc}")
            on_row(row)
    except BaseException:
        client.cancel([f for f, _ in futures.values()])
        raise


# A study this large (ten million draws would take ≈ 40 min and ≈ 37 GB of manifest before the
# first case runs) is almost always a typo; it runs when asked with force.
MAX_CASES_WITHOUT_FORCE = 1_000_000


def sweep(
    cfg: Config,
    spec: SweepSpec,
    executor: Any = None,
    *,
    out_dir: str | Path | None = None,
    workers: int | None = None,
    resume: bool = False,
    write_runs: bool = True,
    progress: bool = False,
    runner: Callable[..., Row] = run_case,
    retry_failed: bool = False,
    force: bool = False,
) -> SweepResult:
    """Run every case of ``spec`` on top of ``cfg``.

    ``executor``: None or ``"local"`` (process pool, one single-threaded worker per core),
    ``"serial"`` (this process), a ``dask.distributed.Client``, or a scheduler address
    (``"tcp://host:8786"``). With ``out_dir`` every case is recorded as it finishes
    (``cases/``), and ``summary.parquet`` is written at the end (also after Ctrl-C);
    ``resume=True`` skips the cases already recorded there, except those whose worker was lost
    (and, with ``retry_failed``, those that ended in an error). A lock file keeps a second
    writer out of the folder; a spec of more than ``MAX_CASES_WITHOUT_FORCE`` cases needs
    ``force``.
    """
    t0 = time.perf_counter()
    n_planned = spec.n_cases
    if n_planned == 0:
        raise ValueError("the sweep spec plans no case (an empty grid list?)")
    if n_planned > MAX_CASES_WITHOUT_FORCE and not force:
        raise ValueError(f"the sweep spec plans {n_planned} cases (more than "
                         f"{MAX_CASES_WITHOUT_FORCE}); pass force=True (--force) if you mean it")
    cases = expand(cfg, spec)
    out = Path(out_dir) if out_dir is not None else None
    # A scheduler that cannot be reached is found before any folder is made.
    client, own_client = (None, False)
    if executor not in (None, "local", "serial"):
        client, own_client = _client(executor)
    done: dict[str, Row] = {}
    lock = None
    try:
        if out is not None:
            lock = store.take_lock(out)
            if (out / store.MANIFEST).exists():
                if not resume:
                    raise ValueError(f"{out} already holds a study; pass resume=True (--resume) "
                                     "to continue it, or choose another folder")
                store.check_same_study(out, cfg, spec)
                store.rekey_rows(out, cases)
                done = store.finished_rows(out, {c.case_id for c in cases}, retry_failed)
            (out / "cases").mkdir(parents=True, exist_ok=True)
            store.remove_stale_temporaries(out)
            store.write_manifest(out, cfg, spec, cases)
        return _sweep_cases(cfg, spec, cases, out, done, executor, client, workers,
                            write_runs, progress, runner, t0)
    finally:
        if own_client and client is not None:
            client.close()
        if lock is not None:
            store.release_lock(lock)


def _sweep_cases(cfg: Config, spec: SweepSpec, cases: list[Case], out: Path | None,
                 done: dict[str, Row], executor: Any, client: Any, workers: int | None,
                 write_runs: bool, progress: bool, runner: Callable[..., Row],
                 t0: float) -> SweepResult:
    todo, seen = [], set(done)
    for c in sorted(cases, key=lambda c: (-c.expected_cost, c.index)):
        if c.case_id not in seen:
            todo.append(c)
            seen.add(c.case_id)  # a repeated config is computed once
    n_skipped = len(cases) - len(todo)
    rows = dict(done)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo), unit="case", desc="sweep")

    def on_row(row: Row) -> None:
        rows[row["case_id"]] = row
        if out is not None:
            store.write_row(out, row)
        if bar is not None:
            bar.update(1)

    call = functools.partial(runner, out_dir=str(out) if out is not None else None,
                             write_runs=write_runs and out is not None)
    try:
        if executor == "serial" or (executor in (None, "local") and (workers == 1 or len(todo) <= 1)):
            if todo:
                warm()
            _run_serial(todo, call, on_row)
        elif executor in (None, "local"):
            warm()  # once in the parent: forked workers inherit the loaded kernels
            _run_pool(todo, call, on_row, workers or default_workers())
        else:
            _run_dask(todo, call, on_row, client)
    finally:
        if bar is not None:
            bar.close()
        table = store.build_table(cases, rows)
        table.attrs["force_windows_s"] = force_windows(cfg)
        if out is not None:
            store.write_table(out, table, store.table_metadata(cfg, spec))
            store.remove_stale_temporaries(out)
    n_failed = int((table["status"] != "ok").sum()) if len(table) else 0
    return SweepResult(table, out, len(cases), len(todo), n_skipped, n_failed,
                       time.perf_counter() - t0)


SCHEDULER_TIMEOUT_S = 5.0


def _client(executor: Any) -> tuple[Any, bool]:
    if isinstance(executor, str):
        try:
            from distributed import Client
        except ImportError:
            raise ValueError("a Dask scheduler needs the optional dependency: "
                             "pip install 'rotordrop[dask]'") from None
        try:
            return Client(executor, timeout=SCHEDULER_TIMEOUT_S), True
        except (OSError, TimeoutError, ValueError) as exc:
            raise ValueError(f"cannot reach the Dask scheduler {executor!r} within "
                             f"{SCHEDULER_TIMEOUT_S:g} s ({exc.__class__.__name__}); is it "
                             "running, and is the address tcp://HOST:PORT?") from None
    if hasattr(executor, "submit") and hasattr(executor, "run"):
        return executor, False
    raise ValueError(f"executor must be None, 'local', 'serial', a dask Client or a scheduler "
                     f"address, got {executor!r}")
