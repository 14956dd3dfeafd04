"""Sweeps: identical tables serially, on the local pool and on a Dask LocalCluster; resume after
SIGKILL of the parent; numerical failures recorded; a killed worker's case retried; Ctrl-C."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from rotordrop.sweep import SweepSpec, load_sweep_table, sweep
from rotordrop.sweep.runner import TIMING_COLUMNS, run_case

CTF = "auxiliary_bearing.friction_torque_coefficient"


@pytest.fixture(scope="module")
def short(preset):
    return preset.with_overrides({"stop.t_end_s": 0.05})


SPEC = SweepSpec(grid={CTF: "0.1:2:4"}, random={"rotor.unbalance_phase_rad": "uniform:0:6.2832"},
                 n_samples=2, seed=11)


def _comparable(df: pd.DataFrame) -> pd.DataFrame:
    return df.drop(columns=[c for c in TIMING_COLUMNS if c in df]).reset_index(drop=True)


def test_same_table_serial_pool_and_dask(short, tmp_path):
    distributed = pytest.importorskip("distributed")
    serial = sweep(short, SPEC, "serial", out_dir=tmp_path / "serial")
    pool = sweep(short, SPEC, "local", workers=2, out_dir=tmp_path / "pool")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        dask = sweep(short, SPEC, client, out_dir=tmp_path / "dask")
    assert serial.n_cases == pool.n_cases == dask.n_cases == 8
    a, b, c = (_comparable(r.table) for r in (serial, pool, dask))
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(a, c)
    assert len({w for w in pool.table["worker"]}) == 2  # both local workers took cases
    on_disk = _comparable(load_sweep_table(tmp_path / "pool"))
    pd.testing.assert_frame_equal(a, on_disk)


def test_table_metadata_and_files(short, tmp_path):
    res = sweep(short, SweepSpec(grid={CTF: [0.1, 2.0]}), "serial", out_dir=tmp_path / "s")
    df = load_sweep_table(tmp_path / "s")
    assert df.attrs["parameter_set"] == "sun2021"
    assert json.loads(df.attrs["sweep_spec_json"])["grid"][CTF] == [0.1, 2.0]
    assert df.attrs["force_windows_s"] == [[0.0, 0.5], [0.5, 5.0], [5.0, 20.0]]
    assert {CTF, "case_id", "seed", "whirl_direction", "max_normal_force_by_window_N[0]"} <= set(df)
    for cid in res.table["case_id"]:
        assert (tmp_path / "s" / "cases" / f"{cid}.nc").exists()
    with pytest.raises(ValueError, match="already holds a study"):
        sweep(short, SweepSpec(grid={CTF: [0.1, 2.0]}), "serial", out_dir=tmp_path / "s")
    with pytest.raises(ValueError, match="different study"):
        sweep(short, SweepSpec(grid={CTF: [0.3]}), "serial", out_dir=tmp_path / "s", resume=True)


def test_numerical_failure_is_recorded(short, tmp_path):
    spec = SweepSpec(grid={"solver.max_steps": [5, 20_000_000]})
    res = sweep(short, spec, "local", workers=2, out_dir=tmp_path / "f")
    t = res.table.set_index("solver.max_steps")
    assert t.loc[5, "termination"] == "max_steps" and t.loc[5, "status"] == "numerical_failure"
    assert t.loc[20_000_000, "status"] == "ok"
    assert res.n_failed == 1


def killing_runner(case, out_dir, write_runs):
    """Kills its own worker process the first time it meets case 1."""
    marker = Path(out_dir) / f"killed-{case.index}"
    if case.index == 1 and not marker.exists():
        marker.write_text("x")
        os.kill(os.getpid(), signal.SIGKILL)
    return run_case(case, out_dir, write_runs)


def test_killed_worker_is_retried(short, tmp_path):
    spec = SweepSpec(grid={CTF: [0.1, 0.2, 0.3, 2.0]})
    res = sweep(short, spec, "local", workers=2, out_dir=tmp_path / "k", runner=killing_runner)
    assert (tmp_path / "k" / "killed-1").exists()
    assert len(res.table) == 4 and set(res.table["status"]) == {"ok"}


def _cli(args, **kw):
    return subprocess.Popen([sys.executable, "-m", "rotordrop", "sweep", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def _wait_for_rows(folder: Path, n: int, proc, timeout=90):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if len(list((folder / "cases").glob("*.json"))) >= n:
            return
        if proc.poll() is not None:
            pytest.fail("the sweep ended before it could be interrupted: " + proc.stderr.read())
        time.sleep(0.05)
    pytest.fail("no cases finished in time")


ARGS = ["--grid", f"{CTF}=0.1:0.9:12", "--set", "stop.t_end_s=0.3", "--workers", "2", "--quiet"]


def test_resume_after_sigkill_recomputes_nothing_finished(tmp_path):
    out = tmp_path / "study"
    proc = _cli([*ARGS, "-o", str(out)])
    _wait_for_rows(out, 3, proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    time.sleep(0.5)  # the workers die with their parent (PR_SET_PDEATHSIG)
    before = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in (out / "cases").glob("*.json")}
    assert 3 <= len(before) < 12
    r = subprocess.run([sys.executable, "-m", "rotordrop", "sweep", *ARGS[:-1], "-o", str(out),
                        "--resume"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert f"{12 - len(before)} run, {len(before)} resumed" in r.stdout
    after = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in (out / "cases").glob("*.json")}
    assert all(after[k] == v for k, v in before.items())  # finished cases untouched
    assert len(load_sweep_table(out)) == 12


def test_ctrl_c_stops_cleanly_and_keeps_finished_cases(tmp_path):
    out = tmp_path / "study"
    proc = _cli([*ARGS, "-o", str(out)])
    _wait_for_rows(out, 2, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err
    df = load_sweep_table(out)
    assert 2 <= len(df) <= 12 and set(df["status"]) == {"ok"}
    assert not list(out.glob("**/*.part"))


def always_killing_runner(case, out_dir, write_runs):
    """The case with index 1 kills its worker every time; every other case is innocent."""
    if case.index == 1:
        time.sleep(0.3)  # let the others be in flight beside it
        os.kill(os.getpid(), signal.SIGKILL)
    return run_case(case, out_dir, write_runs)


def test_only_the_case_whose_worker_died_is_charged(short, tmp_path):
    spec = SweepSpec(grid={CTF: [0.1, 0.2, 0.3, 0.4, 2.0]})
    res = sweep(short, spec, "local", workers=2, out_dir=tmp_path / "k", runner=always_killing_runner)
    t = res.table.set_index("case_index")
    assert t.loc[1, "termination"] == "worker_lost"
    assert (t.drop(index=1)["status"] == "ok").all()  # its neighbours in flight are not charged
    # --resume runs a lost case again (a transient failure gets its retry).
    res2 = sweep(short, spec, "local", workers=2, out_dir=tmp_path / "k", resume=True)
    assert res2.n_run == 1 and set(res2.table["status"]) == {"ok"}


def test_dask_worker_killed_charges_no_innocent_case(short, tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = SweepSpec(grid={CTF: [0.1, 0.2, 0.3, 2.0]})
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        res = sweep(short, spec, client, out_dir=tmp_path / "d", runner=always_killing_runner)
    t = res.table.set_index("case_index")
    assert t.loc[1, "status"] != "ok"
    assert (t.drop(index=1)["status"] == "ok").all()


def test_second_writer_is_locked_out(short, tmp_path):
    from rotordrop.sweep import store

    out = tmp_path / "s"
    lock = store.take_lock(out)
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        lock.write_text(f"{holder.pid}\n")
        with pytest.raises(ValueError, match=f"process {holder.pid}"):
            sweep(short, SweepSpec(grid={CTF: [0.1]}), "serial", out_dir=out)
    finally:
        holder.kill()
        holder.wait()
    # The holder is gone: its stale lock is taken over.
    res = sweep(short, SweepSpec(grid={CTF: [0.1]}), "serial", out_dir=out)
    assert res.n_run == 1 and not (out / ".lock").exists()


def test_unreachable_scheduler_fails_fast_and_creates_nothing(short, tmp_path):
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="cannot reach the Dask scheduler"):
        sweep(short, SweepSpec(grid={CTF: [0.1]}), "tcp://127.0.0.1:1", out_dir=tmp_path / "x")
    assert time.perf_counter() - t0 < 10.0
    assert not (tmp_path / "x").exists()


def test_bad_studies_are_refused(short, tmp_path):
    with pytest.raises(ValueError, match="plans no case"):
        sweep(short, SweepSpec(grid={CTF: []}), "serial")
    big = SweepSpec(grid={CTF: [0.1, 0.2]}, random={"rotor.unbalance_phase_rad": "uniform:0:6"},
                    n_samples=600_000)
    with pytest.raises(ValueError, match="force"):
        sweep(short, big, "serial")
    out = tmp_path / "c"
    sweep(short, SweepSpec(grid={CTF: [0.1]}), "serial", out_dir=out)
    (out / "sweep.json").write_text("{not json")
    with pytest.raises(ValueError, match=r"sweep\.json"):
        sweep(short, SweepSpec(grid={CTF: [0.1]}), "serial", out_dir=out, resume=True)
    out2 = tmp_path / "f"
    sweep(short, SweepSpec(grid={CTF: [0.1]}), "serial", out_dir=out2)
    (out2 / "cases" / "0123456789abcdef.json").write_text('{"case_id": "0123456789abcdef"}')
    with pytest.raises(ValueError, match="does not belong to this study"):
        sweep(short, SweepSpec(grid={CTF: [0.1]}), "serial", out_dir=out2, resume=True)


def test_a_pool_that_breaks_between_results_loses_no_case(monkeypatch):
    """A worker may die after the last result came in, so that the next submit finds the pool
    broken: that case never ran, and goes back uncharged (CI once met the race in the test
    above). A stand-in pool breaks at its second submit; every case still gives one row."""
    from concurrent.futures import Future
    from concurrent.futures.process import BrokenProcessPool

    from rotordrop.sweep import engine
    from rotordrop.sweep.spec import Case

    class BreaksOnce:
        submits = 0

        def __init__(self, *args, **kwargs):
            self._processes = {}

        def submit(self, fn, c):
            BreaksOnce.submits += 1
            if BreaksOnce.submits == 2:
                raise BrokenProcessPool("a worker died")
            f = Future()
            f.set_result(fn(c))
            return f

        def shutdown(self, wait=True, cancel_futures=False):
            pass

    monkeypatch.setattr(engine, "ProcessPoolExecutor", BreaksOnce)
    cases = [Case(index=i, overrides={}, seed=i, case_id=f"c{i}", config_json="{}", expected_cost=1.0)
             for i in range(5)]
    rows = []
    engine._run_pool(cases, lambda c: c.index, rows.append, 2)
    assert sorted(rows) == [0, 1, 2, 3, 4] and BreaksOnce.submits == 6
