import numpy as np
import pytest

from rotordrop import BallBearing, load_preset


@pytest.fixture(scope="session")
def preset():
    return load_preset("sun2021")


@pytest.fixture(scope="session")
def row(preset) -> BallBearing:
    return preset.machine.stations[0].bearing.row


def make_row(**kw) -> BallBearing:
    base = dict(ball_diameter_m=7.938e-3, n_balls=32, pitch_diameter_m=0.1125,
                inner_conformity=0.52, outer_conformity=0.53, contact_angle_rad=np.radians(15))
    base.update(kw)
    return BallBearing(**base)


@pytest.fixture(scope="session")
def paper_runs(preset):
    """The paper's two full cases on the preset: c_Tf = 0.1 (20 s) and c_Tf = 2 (to its stop)."""
    from rotordrop import simulate

    return {ctf: simulate(preset.with_overrides({"auxiliary_bearing.friction_torque_coefficient": ctf}))
            for ctf in (0.1, 2.0)}


def pytest_collection_modifyitems(config, items):
    """The documentation site's build runs last: its gallery runs every model, whose kernels the
    tests before it have compiled into numba's cache by then (from an empty cache, model B's
    alone take minutes)."""
    items.sort(key=lambda item: item.get_closest_marker("site") is not None)
