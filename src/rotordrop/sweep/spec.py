"""Sweep and Monte Carlo specifications, and their deterministic expansion into cases.

A study is a grid (product or zipped axes over any dotted config key) times ``n_samples``
random draws per grid point (distributions over any key, e.g. the unbalance phase or an
initial offset). Case ``i`` draws from ``SeedSequence(seed).spawn(n)[i]``, so its values depend
on its index only, never on which worker runs it or in what order.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ..config import Config
from ..units import to_si, to_si_difference

DISTRIBUTIONS = ("uniform", "normal", "lognormal")


def parse_grid(key: str, spec: Any) -> list[Any]:
    """Values of one grid axis.

    ``"start:stop:n"`` (n values, linear), ``"log:start:stop:n"`` (geometric), a list, or a
    comma-separated string; entries may carry units (``"0.1 mm"``).
    """
    if isinstance(spec, (list, tuple)):
        values = list(spec)
    elif isinstance(spec, (int, float)) and not isinstance(spec, bool):
        values = [spec]
    elif isinstance(spec, str):
        parts = [p.strip() for p in spec.split(":")]
        if parts[0] == "log" and len(parts) == 4:
            a, b, n = float(_num(key, parts[1])), float(_num(key, parts[2])), _count(key, parts[3])
            if a <= 0 or b <= 0:
                raise ValueError(f"grid {key}: log spacing needs positive ends, got {a}, {b}")
            values = list(np.geomspace(a, b, n))
        elif len(parts) == 3 or (len(parts) > 1 and parts[0] != "log"):
            if len(parts) != 3:
                raise ValueError(f"grid {key}: cannot read {spec!r}; use 'start:stop:n'")
            a, b, n = float(_num(key, parts[0])), float(_num(key, parts[1])), _count(key, parts[2])
            values = list(np.linspace(a, b, n))
        elif len(parts) > 1:
            raise ValueError(f"grid {key}: cannot read {spec!r}; use 'log:start:stop:n'")
        else:
            values = [_num(key, p) for p in spec.split(",")]
    else:
        raise ValueError(f"grid {key}: cannot read {spec!r}; use 'start:stop:n', "
                         "'log:start:stop:n' or a list")
    out = [float(v) if isinstance(v, (float, np.floating)) else v for v in values]
    return [to_si(key, v) for v in out]


def _num(key: str, text: str, difference: bool = False) -> Any:
    text = text.strip()
    try:
        return float(text) if any(c in text for c in ".eE") or not text.lstrip("-").isdigit() \
            else int(text)
    except ValueError:
        return (to_si_difference if difference else to_si)(key, text)


def _count(key: str, text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise ValueError(f"grid {key}: the number of points must be an integer, got {text!r}") from None
    if n < 1:
        raise ValueError(f"grid {key}: the number of points must be >= 1, got {n}")
    return n


class Distribution(BaseModel):
    """One random parameter: ``uniform(low, high)``, ``normal(mean, sd)`` or
    ``lognormal(mu, sigma)`` (of the logarithm)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    kind: Literal["uniform", "normal", "lognormal"]
    a: float
    b: float

    @classmethod
    def parse(cls, key: str, spec: Any) -> Distribution:
        if isinstance(spec, Distribution):
            return spec
        if isinstance(spec, dict):
            return cls(**spec)
        parts = [p.strip() for p in str(spec).split(":")]
        if len(parts) != 3 or parts[0] not in DISTRIBUTIONS:
            raise ValueError(f"random {key}: use 'uniform:LOW:HIGH', 'normal:MEAN:SD' or "
                             f"'lognormal:MU:SIGMA', got {spec!r}")
        kind = parts[0]
        conv = (lambda s: float(s)) if kind == "lognormal" else (lambda s: float(_num(key, s)))
        if kind == "normal":  # a standard deviation is a difference (2 degC is 2 K)
            return cls(kind=kind, a=conv(parts[1]), b=float(_num(key, parts[2], difference=True)))
        return cls(kind=kind, a=conv(parts[1]), b=conv(parts[2]))

    def draw(self, rng: np.random.Generator) -> float:
        if self.kind == "uniform":
            return float(rng.uniform(self.a, self.b))
        if self.kind == "normal":
            return float(rng.normal(self.a, self.b))
        return float(rng.lognormal(self.a, self.b))


class SweepSpec(BaseModel):
    """A study: grid axes (``mode`` product or zip) × ``n_samples`` random draws each."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    mode: Literal["product", "zip"] = "product"
    random: dict[str, Distribution] = Field(default_factory=dict)
    n_samples: int = Field(default=1, ge=1, le=10_000_000)
    seed: int = Field(default=20210101, ge=0)

    @field_validator("grid", mode="before")
    @classmethod
    def _parse_grid(cls, v: Any) -> Any:
        return {k: parse_grid(k, s) for k, s in (v or {}).items()}

    @field_validator("random", mode="before")
    @classmethod
    def _parse_random(cls, v: Any) -> Any:
        return {k: Distribution.parse(k, s) for k, s in (v or {}).items()}

    @classmethod
    def from_options(cls, grid: list[str] | None = None, random: list[str] | None = None,
                     **kw: Any) -> SweepSpec:
        """From CLI-style ``KEY=SPEC`` strings."""
        def split(items):
            out = {}
            for item in items or []:
                if "=" not in item:
                    raise ValueError(f"expected KEY=SPEC, got {item!r}")
                k, s = item.split("=", 1)
                out[k.strip()] = s.strip()
            return out
        return cls(grid=split(grid), random=split(random), **kw)

    def grid_points(self) -> list[dict[str, Any]]:
        if not self.grid:
            return [{}]
        keys = list(self.grid)
        if self.mode == "zip":
            lengths = {len(v) for v in self.grid.values()}
            if len(lengths) != 1:
                raise ValueError(f"zip mode needs axes of equal length, got "
                                 f"{ {k: len(v) for k, v in self.grid.items()} }")
            combos = zip(*self.grid.values(), strict=True)
        else:
            combos = itertools.product(*self.grid.values())
        return [dict(zip(keys, c, strict=True)) for c in combos]

    @property
    def n_cases(self) -> int:
        n = len(self.grid_points())
        return n * (self.n_samples if self.random else 1)

    @property
    def is_random(self) -> bool:
        return bool(self.random)


@dataclass(frozen=True)
class Case:
    """One run of a study: its index, overrides, seed and the id (hash of its config)."""

    index: int
    overrides: dict[str, Any]
    seed: int
    case_id: str
    config_json: str = field(repr=False)
    expected_cost: float = 1.0


# Settings that cannot change a simulated number: how often the kernel returns for the progress
# bar, and the post-processing definitions (they change the summary, not the run). A case's id
# leaves them out. A study folder still refuses a resume under other analysis definitions, so
# that its table never mixes two of them; the progress setting it ignores.
# Where the output is kept while the run goes, the contact log and the case's name do not change
# one either. (The keys of the case's schema-1 form, see case_id_of.)
NOT_IN_CASE_ID = (("solver", "segments"), ("solver", "output_in_memory_mb"),
                  ("solver", "contact_log"), ("analysis", None), ("name", None))
NOT_IN_CASE_ID_2 = (("output", "progress_segments"), ("output", "in_memory_mb"),
                    ("output", "contact_log"), ("analysis", None), ("name", None))


# Settings added after studies were first written, at the value that leaves a case as it was:
# left out of the id, so that a case that does not use them keeps the id it had.
_NEUTRAL = (("stop", "min_spin_speed_rad_s", None), ("machine", "drag", {
    "constant_N_m": 0.0, "linear_N_m_s": 0.0, "quadratic_N_m_s2": 0.0}),
    ("machine", "drive", {"torque_N_m": 0.0}), ("machine", "amb", None),
    # steps in the inertial frame: the integrator of every study before the spin frame
    ("solver", "frame", "inertial"))


def _drop_neutral_bearing(b: Any) -> None:
    """A ball bearing's id as it was before the bearing kinds (model.md §14), a roller
    bearing's as it was before the bushing (§15)."""
    if isinstance(b, dict) and b.get("bushing", 1) is None:
        del b["bushing"]
    if isinstance(b, dict) and b.get("kind") == "ball" and b.get("roller", 1) is None:
        del b["kind"], b["roller"]


def _drop_neutral(data: dict) -> None:
    for section, key, neutral in _NEUTRAL:
        part = data.get(section)
        if isinstance(part, dict) and key in part and part[key] == neutral:
            del part[key]
    for st in (data.get("machine") or {}).get("stations") or []:
        for key in ("support", "thermal"):  # a station without: the id it always had
            if st.get(key, 1) is None:
                del st[key]
        _drop_neutral_bearing(st.get("bearing"))
    _drop_neutral_bearing(data.get("auxiliary_bearing"))  # schema 1's
    _drop_neutral_bearing((data.get("lower_bearing") or {}).get("auxiliary_bearing"))


def with_effective_step_policy(data: dict, cfg: Config) -> None:
    """Put the frame and step caps ``cfg``'s steps are taken with into its dump ``data`` (the
    settings as resolved, "auto" and unset caps included): two cases that step alike are one
    case, and one that steps as every rotordrop did before the spin frame keeps its id."""
    from ..touchdown.pack import step_policy

    frame, h_contact, fraction = step_policy(cfg)
    solver = data.setdefault("solver", {})
    solver.update(frame=frame, max_step_contact_s=h_contact, contact_period_fraction=fraction)


def case_id_of(cfg: Config) -> str:
    """The hash of what changes a case's numbers. It is taken of the case's schema-1 form where
    it has one (at most two stations): the id a case had before schema 2, so that a study begun
    then resumes without computing a finished case again."""
    from ..config_v1 import V1_STATION_NAMES, ConfigV1, downgrade

    d1 = downgrade(cfg)
    if d1 is not None:
        data, leave_out = ConfigV1.model_validate(d1).model_dump(mode="json"), NOT_IN_CASE_ID
        names = [s.name for s in cfg.machine.stations]
        if names != list(V1_STATION_NAMES[: len(names)]):
            # they name the summary's keys: cases that differ in them are two cases
            data["station_names"] = names
    else:
        data, leave_out = cfg.model_dump(mode="json"), NOT_IN_CASE_ID_2
    for section, key in leave_out:
        if key is None:
            data.pop(section, None)
        else:
            data.get(section, {}).pop(key, None)
    with_effective_step_policy(data, cfg)
    _drop_neutral(data)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def expand(base: Config, spec: SweepSpec) -> list[Case]:
    """All cases of a study, validated, in index order (deterministic)."""
    points = spec.grid_points()
    reps = spec.n_samples if spec.is_random else 1
    n = len(points) * reps
    seqs = np.random.SeedSequence(spec.seed).spawn(n)
    cases = []
    for i in range(n):
        point = points[i // reps]
        rng = np.random.default_rng(seqs[i])
        over = dict(point)
        for key, dist in spec.random.items():
            over[key] = dist.draw(rng)
        cfg = _case_config(base, over, i)
        seed = int(seqs[i].generate_state(1, dtype=np.uint32)[0])
        cases.append(Case(i, over, seed, case_id_of(cfg), cfg.canonical_json(), _cost(cfg)))
    return cases


def _case_config(base: Config, over: dict[str, Any], index: int) -> Config:
    """The validated config of one case; problems name the key and the case."""
    from ..casefile import ConfigError
    from ..cases import build_config

    try:
        return build_config(base.model_dump(mode="python"), overrides=over)
    except ConfigError as exc:
        raise ConfigError([(k, v, f"{m} (sweep case {index})") for k, v, m in exc.problems]) from None


def _cost(cfg: Config) -> float:
    """Expected run time, for longest-first scheduling (a heuristic, not a promise): low c_Tf
    touchdowns run to t_end in forward whirl, high ones usually stop at the whirl check."""
    t_end = cfg.stop.t_end_s
    if cfg.stop.stop_on_backward_whirl and cfg.stop.whirl_check_time_s < t_end:
        ctf = cfg.machine.stations[0].bearing.ctf
        p_long = 1.0 / (1.0 + math.exp((ctf - 0.5) / 0.1))
        return cfg.stop.whirl_check_time_s + p_long * (t_end - cfg.stop.whirl_check_time_s)
    return t_end
