"""Calibration: move bounded parameters until chosen run metrics meet their targets.

A target is a metric of one case (a few overrides on the base, e.g. c_Tf = 0.1) with the value
it should take and a scale that says how close is close. The loss is the weighted sum of
squared scaled misses. The search has two stages: a space-filling coarse sweep (scrambled
Sobol points in the box, run through the sweep engine, so it uses every worker), then a
bounded local search from the best point (SciPy's Powell method, which needs no gradients).
The result is written as a case file that names its base preset and gives every calibrated
value with its bounds and the targets it meets — a parameter set a reviewer can rerun.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from ._version import __version__
from .analysis.table import summary_row
from .casefile import ConfigError, toml_lines
from .config import SCHEMA_VERSION, Config
from .overrides import schema2_key
from .runfile import atomic_write
from .sweep import SweepSpec, sweep


@dataclass(frozen=True)
class Target:
    """``metric`` of the run ``case`` (overrides on the base) should be ``value`` ± ``scale``."""

    metric: str
    value: float
    scale: float
    case: dict[str, Any] = field(default_factory=dict)
    weight: float = 1.0

    def miss(self, row: dict[str, Any]) -> float:
        v = row.get(self.metric, float("nan"))
        if isinstance(v, bool):
            v = float(v)
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            return 1e3  # the metric does not exist for this run: far from any target
        return self.weight * ((float(v) - self.value) / self.scale) ** 2


@dataclass(frozen=True)
class Parameter:
    key: str
    low: float
    high: float


@dataclass
class CalibrationResult:
    values: dict[str, float]
    loss: float
    metrics: list[float]
    config: Config
    n_runs: int
    history: list[tuple[dict[str, float], float]]


def _loss(targets: list[Target], rows: list[dict[str, Any]]) -> float:
    return float(sum(t.miss(r) for t, r in zip(targets, rows, strict=True)))


def _evaluate(base: Config, params: list[Parameter], targets: list[Target], points: np.ndarray,
              executor: Any, workers: int | None) -> list[list[dict[str, Any]]]:
    """Rows of every target case at every parameter point (one study, zipped)."""
    keys: dict[str, list[Any]] = {p.key: [] for p in params}
    case_keys = sorted({k for t in targets for k in t.case})
    for k in case_keys:
        keys.setdefault(k, [])
    for x in points:
        for t in targets:
            for p, v in zip(params, x, strict=True):
                keys[p.key].append(float(v))
            for k in case_keys:
                keys[k].append(t.case.get(k, _get(base, k)))
    res = sweep(base, SweepSpec(grid=keys, mode="zip"), executor, workers=workers)
    rows = [summary_row(r) for r in res.table.to_dict("records")]
    by_index = {int(r["case_index"]): r for r in rows}
    n_t = len(targets)
    return [[by_index.get(i * n_t + j, {}) for j in range(n_t)] for i in range(len(points))]


def _get(cfg: Config, key: str) -> Any:
    from .overrides import config_value

    return config_value(cfg, key)


def calibrate(
    cfg: Config, targets: list[Target], parameters: list[Parameter], *, n_coarse: int = 16,
    maxiter: int = 40, seed: int = 0, executor: Any = None, workers: int | None = None,
) -> CalibrationResult:
    """Search the box for the parameter values that minimise the target loss."""
    from scipy.optimize import minimize
    from scipy.stats import qmc

    if not targets or not parameters:
        raise ValueError("calibrate needs at least one target and one parameter")
    for p in parameters:
        if not p.low < p.high:
            raise ConfigError([(p.key, [p.low, p.high], "bounds must satisfy low < high")])
    lo = np.array([p.low for p in parameters])
    hi = np.array([p.high for p in parameters])
    unit = qmc.Sobol(len(parameters), scramble=True, seed=seed).random(max(n_coarse, 2))
    points = qmc.scale(unit, lo, hi)
    rows = _evaluate(cfg, parameters, targets, points, executor, workers)
    losses = [_loss(targets, r) for r in rows]
    history = [({p.key: float(v) for p, v in zip(parameters, x, strict=True)}, lv)
               for x, lv in zip(points, losses, strict=True)]
    n_runs = len(points) * len(targets)
    best = int(np.argmin(losses))

    # Local search in unit coordinates, so that every parameter has the same scale.
    cache: dict[tuple[float, ...], float] = {}

    def f(u: np.ndarray) -> float:
        nonlocal n_runs
        u = np.clip(u, 0.0, 1.0)
        key = tuple(np.round(u, 12))
        if key not in cache:
            x = lo + u * (hi - lo)
            r = _evaluate(cfg, parameters, targets, x[None, :], "serial", None)[0]
            n_runs += len(targets)
            cache[key] = _loss(targets, r)
            history.append(({p.key: float(v) for p, v in zip(parameters, x, strict=True)}, cache[key]))
        return cache[key]

    u0 = (points[best] - lo) / (hi - lo)
    opt = minimize(f, u0, method="Powell", bounds=[(0.0, 1.0)] * len(parameters),
                   options={"maxiter": maxiter, "xtol": 1e-4, "ftol": 1e-6})
    u_best = np.clip(opt.x, 0.0, 1.0) if f(opt.x) <= losses[best] else u0
    x_best = lo + u_best * (hi - lo)
    values = {p.key: float(v) for p, v in zip(parameters, x_best, strict=True)}
    final = _evaluate(cfg, parameters, targets, x_best[None, :], "serial", None)[0]
    metrics = [float(r.get(t.metric, float("nan"))) for t, r in zip(targets, final, strict=True)]
    return CalibrationResult(values, _loss(targets, final), metrics, cfg.with_overrides(values),
                             n_runs + len(targets), history)


def calibrated_set_name(path: str | Path, base_preset: str) -> str:
    """The name of a calibrated parameter set: the output file's stem, never a shipped preset's
    name (its run files would cite that preset's provenance)."""
    from .presets import available_presets

    name = Path(path).stem or f"{base_preset}_calibration"
    return name if name not in available_presets() else f"{name}_recalibrated"


def check_targets(cfg: Config, targets: list[Target]) -> None:
    """Refuse a target metric that runs do not report (ConfigError naming it and the allowed
    ones). The metric names come from a 1 ms probe of the base case, not from a list that could
    fall behind the summary."""
    from .analysis.table import summary_row
    from .api import simulate

    probe = simulate(cfg.with_overrides({"stop.t_end_s": 1e-3, "stop.stop_on_backward_whirl": False}))
    row = summary_row(probe.summary)
    allowed = sorted(k for k, v in row.items() if isinstance(v, int | float) and not isinstance(v, bool))
    bad = [(f"calibrate.targets[{i}].metric", t.metric, "no run reports this numeric metric; allowed: "
            + ", ".join(allowed)) for i, t in enumerate(targets) if t.metric not in allowed]
    if bad:
        raise ConfigError(bad)


def _differences(ref: dict[str, Any], new: dict[str, Any]) -> dict[str, Any]:
    """What ``new`` sets differently from ``ref`` (schema-2 case dicts), as a case file's
    content over ``ref``: a station by its name with its different values."""
    out: dict[str, Any] = {}
    for k, v in new.items():
        old = ref.get(k)
        if k == "parameter_set" or v is None or v == old:
            continue
        if isinstance(v, dict) and isinstance(old, dict):
            if d := _differences(old, v):
                out[k] = d
        elif isinstance(v, (list, tuple)) and v and all(isinstance(x, dict) for x in v):
            by_name = {x.get("name"): x for x in (old or ()) if isinstance(x, dict)}
            out[k] = [{"name": x["name"], **_differences(by_name.get(x["name"], {}), x)} for x in v]
        else:
            out[k] = v
    return out


def write_calibrated_case(result: CalibrationResult, path: str | Path, base_preset: str,
                          targets: list[Target], parameters: list[Parameter], note: str = "") -> Path:
    """The calibrated parameter set as a case file (``load_config`` reads it), with provenance."""
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    lines = [
        f"# rotordrop {__version__} calibration, {now}: {note or 'calibrated parameter set'}",
        f"# loss {result.loss:.4g} after {result.n_runs} runs; targets met:",
    ]
    for t, m in zip(targets, result.metrics, strict=True):
        lines.append(f"#   {t.metric} = {m:.6g} (target {t.value:g} ± {t.scale:g}) for case {t.case}")
    lines += [f"schema_version = {SCHEMA_VERSION}", f'preset = "{base_preset}"',
              f'parameter_set = "{calibrated_set_name(path, base_preset)}"']
    # Every value that differs from the base preset: the calibrated ones and the settings of the
    # case the calibration ran on, so that the file reruns exactly that parameter set.
    from .presets import load_preset

    lines += toml_lines(_differences(load_preset(base_preset).model_dump(mode="python"),
                                     result.config.model_dump(mode="python")),
                        notes={schema2_key(result.config, p.key): f"calibrated within "
                               f"[{p.low:g}, {p.high:g}]" for p in parameters})
    text = "\n".join(lines) + "\n"
    tomllib.loads(text)  # what is written must read back
    return atomic_write(Path(path), lambda tmp: tmp.write_text(text))


def read_spec(data: dict[str, Any]) -> tuple[list[Target], list[Parameter], dict[str, Any]]:
    """The ``[calibrate]`` section of a case file: ``parameters = {key = [low, high]}``,
    ``[[calibrate.targets]]`` with ``metric``, ``value``, ``scale``, optional ``case`` and
    ``weight``, and optional ``n_coarse``, ``maxiter``, ``seed``, ``note``."""
    sec = data.get("calibrate")
    if not isinstance(sec, dict):
        raise ConfigError([("calibrate", None, "a [calibrate] section is required")])
    from .casefile import unknown_key_text

    allowed = ["maxiter", "n_coarse", "note", "parameters", "seed", "targets"]
    if unknown := [k for k in sec if k not in allowed]:
        raise ConfigError([(f"calibrate.{k}", sec[k], unknown_key_text(k, allowed))
                           for k in unknown])
    params = []
    for key, b in (sec.get("parameters") or {}).items():
        where = f"calibrate.parameters.{key}"
        if not (isinstance(b, list) and len(b) == 2
                and all(isinstance(x, int | float) and not isinstance(x, bool) for x in b)):
            raise ConfigError([(where, b, "give [low, high], two numbers in SI")])
        low, high = float(b[0]), float(b[1])
        if not (np.isfinite(low) and np.isfinite(high) and low < high):
            raise ConfigError([(where, b, "bounds must be finite with low < high")])
        params.append(Parameter(key, low, high))
    targets = []
    for i, t in enumerate(sec.get("targets") or []):
        try:
            targets.append(Target(metric=str(t["metric"]), value=float(t["value"]),
                                  scale=float(t["scale"]), case=dict(t.get("case", {})),
                                  weight=float(t.get("weight", 1.0))))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError([(f"calibrate.targets[{i}]", t, f"needs metric, value, scale ({exc})")]) \
                from None
        if targets[-1].scale <= 0:
            raise ConfigError([(f"calibrate.targets[{i}].scale", t["scale"], "must be > 0")])
    if not params or not targets:
        raise ConfigError([("calibrate", None, "needs parameters and at least one target")])
    opts = {k: sec[k] for k in ("n_coarse", "maxiter", "seed", "note") if k in sec}
    return targets, params, opts
