"""Python driver: validate, pack, integrate (returning for progress and the whirl check), classify,
package a Result."""

from __future__ import annotations

import shutil
import tempfile
import time
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..config import Config, stations
from ..config_v1 import shown_key
from ..models import get_model
from ..models.common import layout as L
from ..solver import layout as S
from ..solver.integrator import Output, State, integrate, is_compiled, peak_memory, start
from .output import (
    CHUNK_ROWS,
    LOG_ROWS,
    FileSink,
    MemorySink,
    chunk_values,
    log_values,
    open_lazily,
    values_per_sample,
)
from .pack import (
    absolute_tolerances,
    initial_contact_problems,
    initial_mode,
    initial_state,
    mode_fields,
    n_error_states,
    n_output_samples,
    output_plan_problems,
    pack_parameters,
    solver_vector,
    state_index,
)
from .result import Result
from .stopping import TERMINATION_BY_STATUS
from .whirl import ROUND_SPANS, classify_whirl, filter_length_s, gravity_across_spin, stops_run

ProgressCallback = Callable[[float, float], Any]


def run_touchdown(cfg: Config, *, progress: ProgressCallback | bool | None = None,
                  run_file: str | Path | None = None,
                  analyse: Callable[[Result], None] | None = None) -> Result:
    """Integrate one touchdown: the solver's result. Termination is a value
    (``Result.termination``), not an exception. The public :func:`rotordrop.simulate` adds the
    metrics and the invariants through ``analyse`` (called on the result before any file is
    finished, so that the run file holds them); without it the summary says only whether the
    integration failed.

    ``progress`` is a callable ``(t_now, t_end)`` called ``output.progress_segments`` times over the run,
    or ``True`` for a tqdm bar over simulated time. The kernel returns to Python at those points
    (and at the whirl check) without ending a step there, so neither changes a number.

    Memory stays bounded: the kernel's output buffers are emptied as the run goes, into memory
    while the planned output is below ``output.in_memory_mb``, else into a NetCDF file
    that the result's dataset then reads lazily. ``run_file``: write the run file there
    (atomically, as ``save_result`` does); a large run streams into it directly.
    """
    if not isinstance(cfg, Config):
        raise TypeError("cfg must be a rotordrop Config (see rotordrop.load_preset)")
    cfg = Config.model_validate(cfg.model_dump())  # re-validate: never run an invalid case
    if problems := initial_contact_problems(cfg) + output_plan_problems(cfg):
        from ..casefile import ConfigError

        raise ConfigError(problems)
    wall0 = time.perf_counter()
    dt_out = 1.0 / cfg.output.rate_hz
    n_out = n_output_samples(cfg)
    planned_bytes = n_out * values_per_sample(cfg) * 8
    spill = planned_bytes > cfg.output.in_memory_mb * 2**20
    path = None
    sink: MemorySink | FileSink = MemorySink(cfg, dt_out)
    ds = None
    try:
        if spill:
            folder = (Path(run_file).parent if run_file is not None
                      else Path(tempfile.gettempdir()))
            _check_room(folder, planned_bytes // (4 if run_file is not None else 1), cfg)
            if run_file is not None:
                path = temporary_beside(Path(run_file))
            else:
                path = Path(tempfile.mkdtemp(prefix="rotordrop-")) / "run.nc"
            sink = FileSink(cfg, dt_out, path, n_out, compress=run_file is not None)
        with _DeferredInterrupt() as interrupt:
            termination, stats, t, y, t_kernel = _run(cfg, sink, progress, interrupt)
        if isinstance(sink, FileSink):
            sink.finish()
            ds = open_lazily(path)
        else:
            ds = sink.finish()
        res = Result.from_run(cfg, ds, termination, stats, t, y, time.perf_counter() - wall0)
        res.stats["integration_wall_time_s"] = t_kernel
        reasons = [f"numerical failure: {termination}"] if res.is_numerical_failure else []
        res.summary["valid_result"] = not reasons
        res.summary["invalid_reasons"] = reasons
        if analyse is not None:
            analyse(res)
        if isinstance(sink, FileSink):
            digest = sink.digests.hexdigest()
            if run_file is not None:
                from ..runfile import finish_streamed_run_file

                # Let go of the analysis' view (and its time index) before opening the final file.
                ds.close()
                res.dataset = ds = None
                res.dataset = open_lazily(finish_streamed_run_file(res, path, Path(run_file),
                                                                   digest))
            else:
                res.attach_store(path, digest)
        elif run_file is not None:
            from ..runfile import save_result

            save_result(res, run_file)
    except BaseException:
        # Nothing of a failed or interrupted run is left behind: no temporary file or folder.
        if ds is not None:
            ds.close()
        if isinstance(sink, FileSink):
            sink.abort()
        if path is not None:
            path.unlink(missing_ok=True)
            if run_file is None and path.parent.name.startswith("rotordrop-"):
                shutil.rmtree(path.parent, ignore_errors=True)
        raise
    return res


def _check_room(folder: Path, need: int, cfg: Config) -> None:
    """Refuse, before any computing, a run whose samples the disk cannot hold (a run file is
    compressed about fourfold; a temporary file is not)."""
    import shutil

    folder = folder if folder.exists() else Path.cwd()
    free = shutil.disk_usage(folder).free
    if need > free:
        from ..casefile import ConfigError

        raise ConfigError([(shown_key(cfg, "output.rate_hz"), cfg.output.rate_hz,
                            f"with stop.t_end_s = {cfg.stop.t_end_s:g} s the output needs about "
                            f"{need / 2**30:.1f} GiB in {folder} and {free / 2**30:.1f} GiB are "
                            "free; lower the rate or the end time, or free space")])


def temporary_beside(path: Path) -> Path:
    """A hidden temporary name beside ``path`` (renamed into place when the file is complete)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    return path.parent / f".{path.name}.{uuid.uuid4().hex[:12]}.part"


def compile_expected(model: str = "rigid_3dof") -> bool:
    """Whether the next run of ``model`` compiles the integration kernel (no compiled version in
    this process and none in numba's on-disk cache), so that a first run can say why it waits."""
    return not is_compiled(get_model(model).tag)


class _DeferredInterrupt:
    """Ctrl-C during a run is taken at the driver's next return from the kernel, not inside a
    file library (where it could land in a callback that ignores it): the run stops with a
    KeyboardInterrupt at a point where everything can be cleaned up."""

    def __init__(self) -> None:
        self.pending = False
        self._old = None

    def __enter__(self) -> _DeferredInterrupt:
        import signal
        import threading

        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            self._old = signal.signal(signal.SIGINT, self._note)
        return self

    def _note(self, signum, frame) -> None:
        self.pending = True

    def check(self) -> None:
        if self.pending:
            self.pending = False
            raise KeyboardInterrupt

    def __exit__(self, exc_type, exc, tb) -> None:
        if self._old is not None:
            import signal

            signal.signal(signal.SIGINT, self._old)
        if exc_type is None:
            self.check()  # an interrupt that came after the last return still stops the run


def _run(cfg: Config, sink, progress, interrupt: _DeferredInterrupt):
    """Integrate the case, emptying the kernel's buffers into ``sink``; (termination, stats,
    t reached, final state, kernel wall time)."""
    model = get_model(cfg.model)
    w = model.wiring
    room = S.log_room(w.channel_slot.size)  # log rows one step can write
    p = pack_parameters(cfg)
    y = initial_state(cfg)
    mode = initial_mode(y, p, cfg.initial_state.inner_ring_speed_rad_s, cfg.model)
    atol = absolute_tolerances(cfg)
    sv = solver_vector(cfg)
    t_end = cfg.stop.t_end_s
    dt_out = sv[S.SV_OUT_DT]
    n_out = n_output_samples(cfg)
    n_state = y.size
    n_err = n_error_states(cfg)
    # Rows one step can write, and rows a located peak can reach back (two steps).
    h_max = max(sv[S.SV_HMAX_FREE], sv[S.SV_HMAX_CONTACT])
    reserve = int(np.ceil(h_max / dt_out)) + 4
    lookback = 2 * reserve
    cap = min(max(CHUNK_ROWS, 4 * (reserve + lookback)), n_out + 1)
    out_y = np.zeros((cap, n_state))
    out_o = np.zeros((cap, L.N_OBS))
    out_mode = np.zeros((cap, len(mode_fields(cfg))))
    out_peak = np.zeros((cap, w.peak_obs.size))
    clog = np.full((LOG_ROWS, S.N_LOG), np.nan)
    cstate = np.zeros((w.channel_slot.size, S.N_CSTATE))
    cstate[:, S.CS_LAST_ROW] = -1.0
    ptr = np.zeros(S.N_PTR, dtype=np.int64)
    ptr[S.PTR_TOTAL] = n_out
    ptr[S.PTR_RESERVE] = reserve
    peak = np.zeros(w.peak_obs.size)
    stats = np.zeros(L.N_STAT)
    for i in L.FIRST_TIME_STATS:  # "never" until it happens
        stats[i] = -1.0
    f = np.zeros(n_state)
    o_cur = np.zeros(L.N_OBS)
    g_cur = np.zeros(L.N_EVENT)
    work = np.zeros(model.n_work)
    # A start in contact (only with initial_state.allow_initial_contact) is a contact at t = 0.
    fields = [name for name, _, _ in mode_fields(cfg)]
    starts = [("axial_contact", L.ST_NAC, L.ST_T_AC)] + [
        (L.station_slot("radial_contact", k), L.ST_NRC_K[k], L.ST_T_RC_K[k])
        for k in range(L.MAX_STATIONS)]
    for flag, st_n, st_t in starts:
        if flag in fields and mode[fields.index(flag)] == 1:
            stats[st_n] += 1.0
            stats[st_t] = 0.0
    h_state = np.array([cfg.solver.first_step_s, 1.0, 0.0])
    st = State(y, f, mode, o_cur, g_cur, work, h_state)
    start(model.tag, 0.0, st, p)
    for ch, slot in enumerate(w.channel_slot):
        cstate[ch, S.CS_COUNT] = stats[w.channel_onset_stat[ch]]
        if slot >= 0 and mode[slot] == 1:
            cstate[ch, S.CS_OPEN] = 1.0
            cstate[ch, S.CS_ON] = 0.0
            cstate[ch, S.CS_PEAK] = abs(o_cur[w.channel_force[ch]])
            cstate[ch, S.CS_QMAX] = abs(o_cur[w.channel_secondary[ch]])
    # The last accepted step (dense output and peak channels) for the peak search.
    out = Output(out_y, out_o, out_mode, out_peak, peak, ptr, clog, cstate)
    mem = peak_memory(n_state, mode, w.peak_obs.size)

    def flush(t_now: float, final: bool = False) -> None:
        """Hand the finished rows to the sink; keep the ones a later peak may still change."""
        used = int(ptr[S.PTR_NEXT] - ptr[S.PTR_BASE])
        keep = 0 if final else min(lookback, used)
        m = used - keep
        if m > 0:
            sink.append(chunk_values(cfg, sink.cols, out_y[:m], out_o[:m], out_mode[:m],
                                     out_peak[:m]))
            for a in (out_y, out_o, out_mode, out_peak):
                a[:keep] = a[m:used].copy()
            ptr[S.PTR_BASE] += m
        nonlocal clog, out
        n_log = int(ptr[S.PTR_LOG_NEXT] - ptr[S.PTR_LOG_BASE])
        # A contact ended more than two steps ago can no longer gain a located peak.
        done = n_log if final else int(np.searchsorted(clog[:n_log, S.LG_OFF],
                                                       t_now - 2.0 * h_max))
        if done > 0:
            sink.append_log(log_values(clog[:done]))
            clog[: n_log - done] = clog[done:n_log].copy()
            ptr[S.PTR_LOG_BASE] += done
        elif not final and clog.shape[0] - n_log <= room:
            # Thousands of contacts within two steps (chatter): the log grows rather than hand
            # over rows that may still change, or stall the run.
            clog = np.concatenate([clog, np.full_like(clog, np.nan)])
            out = out._replace(log=clog)

    # Progress points (returns that end no step); without a progress report the kernel returns
    # only to have its buffers emptied and at the whirl check (each return costs ~10 µs).
    returns = (np.linspace(0.0, t_end, cfg.output.progress_segments + 1)[1:] if progress
               else np.empty(0))
    check_t = cfg.stop.whirl_check_time_s
    check = cfg.stop.stop_on_backward_whirl and check_t < t_end
    # The whirl check is a step end (the paper stops *at* 0.5 s); the progress points are not.
    stops = [check_t, t_end] if check else [t_end]
    bar = None
    if progress is True:
        import sys

        from tqdm.auto import tqdm

        if compile_expected(cfg.model):
            print(f"rotordrop: compiling the {cfg.model} kernels (first run only: about 40 s "
                  "for rigid_3dof, minutes for the others; cached after; `rotordrop "
                  "warm-cache` does it ahead)", file=sys.stderr, flush=True)
        bar = tqdm(total=t_end, unit="s", desc="touchdown", leave=False)
    t = 0.0
    termination = "completed"
    t_kernel = 0.0
    try:
        for t_stop in stops:
            while t < t_stop and termination == "completed":
                i_ret = int(np.searchsorted(returns, t, side="right"))
                t_ret = min(float(returns[i_ret]) if i_ret < returns.size else t_stop, t_stop)
                tk = time.perf_counter()
                t = integrate(model.tag, t, t_ret, t_stop, st, p, atol, sv, stats, out, mem)
                t_kernel += time.perf_counter() - tk
                interrupt.check()
                if (cap - (ptr[S.PTR_NEXT] - ptr[S.PTR_BASE]) < reserve + lookback
                        or clog.shape[0] - (ptr[S.PTR_LOG_NEXT] - ptr[S.PTR_LOG_BASE])
                        < max(clog.shape[0] // 2, room + 1)):
                    flush(t)
                status = int(stats[S.ST_STATUS])
                if status != S.STATUS_RUNNING:
                    termination = TERMINATION_BY_STATUS[status]
                elif not np.all(np.isfinite(y[:n_err])):
                    termination = "numerical_failure"
                if termination == "completed" and t < t_ret and t < t_stop:
                    continue  # back only to have the buffers emptied
                if bar is not None:
                    bar.update(t - bar.n)
                elif callable(progress):
                    progress(t, t_end)
            if termination != "completed":
                break
            if check and t_stop == check_t and _backward_at_check(
                    cfg, _state_reader(cfg, sink, out_y, ptr), stats):
                termination = "backward_whirl"
                break
    finally:
        if bar is not None:
            bar.close()
    # Contacts still open at the end are logged with no end time.
    for ch in range(w.channel_slot.size):
        if cstate[ch, S.CS_OPEN] == 1.0:
            row = int(ptr[S.PTR_LOG_NEXT] - ptr[S.PTR_LOG_BASE])
            if row >= clog.shape[0]:
                flush(t, final=True)
                row = 0
            clog[row] = (ch, cstate[ch, S.CS_ON], np.nan, cstate[ch, S.CS_PEAK],
                         cstate[ch, S.CS_T_PEAK], cstate[ch, S.CS_QMAX])
            ptr[S.PTR_LOG_NEXT] += 1
    flush(t, final=True)
    return termination, stats, t, y, t_kernel


def _state_reader(cfg: Config, sink, out_y: np.ndarray, ptr: np.ndarray):
    """``read(name, i0, i1)``: a state's samples, from the sink and the rows still buffered."""
    base = int(ptr[S.PTR_BASE])

    def read(name: str, i0: int, i1: int, station: int = 0) -> np.ndarray:
        parts = []
        if i0 < base:
            v = sink.read(name, i0, min(i1, base))
            parts.append(v[:, station] if v.ndim == 2 else v)
        if i1 > base:
            j = state_index(cfg, L.station_slot(name, station) if name in L.STATION_STATES
                            else name)
            parts.append(out_y[max(i0, base) - base : i1 - base, j])
        return np.concatenate(parts) if len(parts) > 1 else parts[0]

    read.n = int(ptr[S.PTR_NEXT])
    return read


def _backward_at_check(cfg: Config, read, stats: np.ndarray) -> bool:
    """The paper's stop rule at the check time: the whirl verdict over the check window, at
    every AB that has touched, against ``stop.backward_whirl_rule``. ``read(name, i0, i1)``
    gives a state's samples; only the window and the whirl filter's reach are read."""
    dt_out = 1.0 / cfg.output.rate_hz
    t1 = cfg.stop.whirl_check_time_s
    t0 = t1 - cfg.stop.whirl_check_window_s
    t_from = t0 - 0.5 * filter_length_s(cfg)
    if gravity_across_spin(cfg):  # the whirl must have gone round over the span before t1
        t_from = min(t_from, t1 - ROUND_SPANS * (t1 - t0))
    i0 = max(int(np.floor(t_from / dt_out)) - 3, 0)
    i1 = read.n
    t_s = np.arange(i0, i1) * dt_out
    spin = read("spin_speed", i0, i1)
    for st in stations(cfg):
        verdict = classify_whirl(
            t_s, read("whirl_angle", i0, i1, st.index), read("inner_ring_speed", i0, i1, st.index),
            spin, t0, t1, filter_s=filter_length_s(cfg),
            ring_stopped_speed_rad_s=cfg.stop.ring_stopped_fraction * cfg.initial_state.spin_speed_rad_s,
            had_contact=stats[L.station_stat("first_radial_contact_s", st.index)] >= 0.0,
            must_go_round=gravity_across_spin(cfg))
        if stops_run(verdict, cfg.stop.backward_whirl_rule):
            return True
    return False
