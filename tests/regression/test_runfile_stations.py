"""Run files and the station dimension: files written before it (by rotordrop 8118c9d, kept in
``data/runfiles``) load in today's layout with the numbers they were written with, and today's
files carry the dimension through a save and a load."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rotordrop.analysis.invariants import check_invariants
from rotordrop.analysis.metrics import touchdown_metrics
from rotordrop.runfile import load_result, save_result

from .same import same

DATA = Path(__file__).parent / "data" / "runfiles"
OLD = {"A": DATA / "model_a_before_stations.nc", "B": DATA / "model_b_before_stations.nc"}


@pytest.mark.parametrize("model", ["A", "B"])
def test_a_file_from_before_the_stations_loads_in_todays_layout(model):
    res = load_result(OLD[model])
    ds = res.dataset
    raw = xr.open_dataset(OLD[model], engine="h5netcdf")
    try:
        names = ["upper"] if model == "A" else ["upper", "lower"]
        assert list(ds["station"].values) == names
        assert ds["normal_force"].dims == ("time", "station")
        assert not [v for v in ds.variables if str(v).endswith("_lower")
                    or str(v).endswith("_lower_peak")]
        for k, suffix in enumerate(["", "_lower"][: len(names)]):
            for var in ("normal_force", "whirl_angle", "radial_contact", "normal_force_peak", "x"):
                slot = var.replace("_peak", suffix + "_peak") if var.endswith("_peak") else var + suffix
                np.testing.assert_array_equal(ds[var].isel(station=k).values, raw[slot].values)
        # The metrics computed on the loaded file are those its own rotordrop wrote.
        fresh = touchdown_metrics(ds, res.config, res.stats)
        shared = [k for k in fresh if k in res.summary]
        assert len(shared) > 40
        differ = [k for k in shared if not same(fresh[k], res.summary[k])]
        assert not differ, {k: (res.summary[k], fresh[k]) for k in differ}
        if model == "B":
            assert res.summary["lower_n_radial_contacts"] >= 1
            assert fresh["lower_whirl_direction"] == res.summary["lower_whirl_direction"]
        assert check_invariants(ds, res.config, res.summary, res.stats) == []
    finally:
        raw.close()
        res.close()


@pytest.mark.parametrize("model", ["A", "B"])
def test_an_old_file_saved_again_keeps_its_numbers_and_the_dimension(model, tmp_path):
    res = load_result(OLD[model])
    out = save_result(res, tmp_path / "again.nc")
    again = load_result(out)
    try:
        assert again.dataset["normal_force"].dims == ("time", "station")
        for var in ("normal_force", "inner_ring_speed", "spin_speed", "contact_onset_time"):
            np.testing.assert_array_equal(again.dataset[var].values, res.dataset[var].values)
        assert again.summary == res.summary or all(
            same(again.summary[k], res.summary[k]) for k in res.summary)
    finally:
        again.close()
        res.close()


def test_figures_and_report_of_an_old_model_b_file():
    import matplotlib

    matplotlib.use("Agg")
    from rotordrop.analysis.plots import plot_normal_force, plot_orbit
    from rotordrop.analysis.report import run_report_html

    res = load_result(OLD["B"])
    try:
        ax = plot_orbit(res)
        assert len([ln for ln in ax.get_lines() if "lower" in str(ln.get_label())]) == 2
        ax = plot_normal_force(res)
        assert any("lower" in str(ln.get_label()) for ln in ax.get_lines())
        assert "Lower AB" in run_report_html(res)
    finally:
        res.close()


def test_two_stations_streamed_to_a_file_and_copied_block_by_block(tmp_path):
    """Model B with both ABs: the run streamed into a file as it goes, the in-memory run, and
    the streamed run saved again block by block hold the same numbers in the same layout, and
    each file verifies against its digest."""
    import rotordrop as rd
    from rotordrop.touchdown import output

    cfg = rd.load_preset("sun2021_b").with_overrides({"stop.t_end_s": 0.05})
    ref = rd.simulate(cfg)
    # The plan counts a value per station (what the memory bound and the disk check use).
    per_sample = sum(int(np.prod([ref.dataset.sizes[d] for d in v.dims if d != "time"]))
                     for v in ref.dataset.data_vars.values() if "time" in v.dims)
    assert output.values_per_sample(cfg) == per_sample > len(output.columns(cfg))
    streamed = rd.simulate(cfg.with_overrides({"solver.output_in_memory_mb": 0}),
                           run_file=tmp_path / "streamed.nc")
    loaded = load_result(tmp_path / "streamed.nc")
    copied = load_result(save_result(loaded, tmp_path / "copied.nc"))  # lazily read: blockwise
    try:
        for res in (streamed, loaded, copied):
            assert res.dataset["normal_force"].dims == ("time", "station")
            for name in ref.dataset.variables:
                a, b = ref.dataset[name].values, res.dataset[name].values
                assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
    finally:
        for res in (copied, loaded, streamed, ref):
            res.close()


def test_a_station_cannot_be_read_from_a_dataset_without_the_dimension():
    """A pre-station dataset opened directly (not through load_result): reading its lower AB
    must fail, not give the upper AB's numbers."""
    from rotordrop.touchdown.output import read

    raw = xr.open_dataset(OLD["B"], engine="h5netcdf")
    try:
        assert read(raw, "normal_force", 0, 5, 0).shape == (5,)
        with pytest.raises(ValueError, match="no station dimension"):
            read(raw, "normal_force", 0, 5, 1)
    finally:
        raw.close()
