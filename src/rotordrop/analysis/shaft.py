"""A flexible rotor's shaft after a run (model flexible, model.md §13): every node's lateral
displacement u = T q from the run's reduced coordinates, block by block (bounded memory for a
run of any length), the metrics of its deflection and bending, and the displacements of chosen
nodes as a dataset. The deflected-shape figure (``plots.plot_shaft``) reads the same."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..touchdown.output import blocks, n_samples, read

if TYPE_CHECKING:
    import xarray as xr

    from ..config import Config


def _geometry(cfg: Config):
    from ..models.flexible.pack import fe_rotor, reduced, station_nodes

    rot = fe_rotor(cfg.machine.rotor.finite_elements)
    return reduced(cfg), rot.nodes_m - rot.center_of_mass_m, station_nodes(cfg)


def displacement_blocks(ds: xr.Dataset, cfg: Config, i0: int = 0, i1: int | None = None
                        ) -> Iterator[tuple[int, int, np.ndarray]]:
    """``(a, b, u)`` in time order, u[i, node] = (x, y) of every node at samples a … b − 1
    (m), from the stations' journal points and the modes' amplitudes through T."""
    if cfg.model != "flexible":
        raise ValueError(f"the run's model is {cfg.model}: only model flexible has a shaft's "
                         "nodes")
    red, _, _ = _geometry(cfg)
    n_modes = cfg.machine.rotor.n_modes
    names = ["x", "y", *(f"modal_amplitude_{j}" for j in range(n_modes))]
    for a, b, v in blocks(ds, names, i0=i0, i1=i1, station=None):
        x, y = np.asarray(v["x"]), np.asarray(v["y"])
        q = np.column_stack([x[:, 0], y[:, 0], x[:, 1], y[:, 1],
                             *(v[f"modal_amplitude_{j}"] for j in range(n_modes))])
        u = q @ red.T.T  # x, y, α, β per node
        yield a, b, np.stack([u[:, 0::4], u[:, 1::4]], axis=-1)


def bending(u: np.ndarray, z: np.ndarray, nodes: Sequence[int]) -> np.ndarray:
    """|u − u_line|: each node's displacement from the straight line through the two
    stations' journal points (the shaft's elastic deflection; 0 for a rigid motion)."""
    k0, k1 = nodes
    s = (z - z[k0]) / (z[k1] - z[k0])
    line = u[:, k0, None, :] + s[None, :, None] * (u[:, k1, None, :] - u[:, k0, None, :])
    return np.hypot(*np.moveaxis(u - line, -1, 0))


def shaft_metrics(ds: xr.Dataset, cfg: Config) -> dict[str, Any]:
    """The largest lateral displacement ‖u‖ of any node over the run and where, the largest
    bending (``bending``) and where, and the largest ‖u‖ of each of ``analysis.shaft_nodes``
    (``max_shaft_deflection_node_<k>_m``)."""
    _, z, st_nodes = _geometry(cfg)
    u_max = np.zeros(z.size)
    b_max = np.zeros(z.size)
    for _, _, u in displacement_blocks(ds, cfg):
        u_max = np.maximum(u_max, np.hypot(u[..., 0], u[..., 1]).max(axis=0, initial=0.0))
        b_max = np.maximum(b_max, bending(u, z, st_nodes).max(axis=0, initial=0.0))
    iu, ib = int(np.argmax(u_max)), int(np.argmax(b_max))
    return {
        "max_shaft_deflection_m": float(u_max[iu]),
        "max_shaft_deflection_node": iu,
        "max_shaft_bending_m": float(b_max[ib]),
        "max_shaft_bending_node": ib,
        # one scalar each (study tables hold scalars)
        **{f"max_shaft_deflection_node_{k}_m": float(u_max[k]) for k in cfg.analysis.shaft_nodes},
    }


def node_displacements(result, nodes: Sequence[int] | None = None,
                       window: Sequence[float] | None = None) -> xr.Dataset:
    """The lateral displacements x, y (m) of ``nodes`` (``analysis.shaft_nodes``, else every
    node) over ``window`` (s; the whole run by default), as a dataset over (time, node) with
    each node's height above the centre of mass."""
    import xarray as xr

    cfg = result.config
    ds = result.dataset
    _, z, _ = _geometry(cfg)
    nodes = list(cfg.analysis.shaft_nodes or range(z.size)) if nodes is None else list(nodes)
    bad = [k for k in nodes if not 0 <= k < z.size]
    if bad:
        raise ValueError(f"nodes {bad}: the rotor has nodes 0 … {z.size - 1}")
    n = n_samples(ds)
    t = read(ds, "time")
    i0, i1 = (0, n) if window is None else (int(np.searchsorted(t, window[0])),
                                            int(np.searchsorted(t, window[1], side="right")))
    parts = [u[:, nodes] for _, _, u in displacement_blocks(ds, cfg, i0, i1)]
    u = np.concatenate(parts) if parts else np.zeros((0, len(nodes), 2))
    return xr.Dataset(
        {"x": (("time", "node"), u[..., 0], {"units": "m", "long_name": "node displacement, x"}),
         "y": (("time", "node"), u[..., 1], {"units": "m", "long_name": "node displacement, y"})},
        coords={"time": t[i0:i1], "node": nodes,
                "height": ("node", z[nodes], {"units": "m",
                                              "long_name": "height above the centre of mass"})})
