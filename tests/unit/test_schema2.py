"""Schema 2 of the case files (the machine as rotor + named stations, one class per model) and
its compatibility with schema 1: files, keys, case ids and messages."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

import rotordrop as rd
from rotordrop.casefile import ConfigError, config_from_data, config_to_toml
from rotordrop.cases import build_config
from rotordrop.config import PRE_SPIN_FRAME_SOLVER, Config, stations
from rotordrop.config_v1 import ConfigV1, downgrade, upgrade
from rotordrop.presets import available_presets
from rotordrop.sweep.spec import case_id_of

ROOT = Path(__file__).parents[2]
SCHEMA1_FILES = ROOT / "tests" / "regression" / "data" / "casefiles_schema1"
CTF1 = "auxiliary_bearing.friction_torque_coefficient"


@pytest.mark.parametrize("name", available_presets())
def test_every_preset_goes_to_schema_2_and_back_unchanged(name):
    from rotordrop.casefile import case_schema_version
    from rotordrop.config_v1 import SCHEMA_VERSION_1
    from rotordrop.presets import _module

    data = _module(name).parameters()
    if case_schema_version(data) != SCHEMA_VERSION_1:  # a model schema 1 never had
        assert downgrade(rd.load_preset(name)) is None
        return
    v1 = ConfigV1.model_validate(data)
    cfg = Config.model_validate(upgrade(v1))
    assert cfg == rd.load_preset(name)
    assert downgrade(cfg) == v1.model_dump(mode="python")


# Ids computed by rotordrop 968aa93 (schema 1): a study begun then resumes today, with the step
# policy it ran with stated (solver.frame and the caps of before the spin frame).
PRE = {f"solver.{k}": v for k, v in PRE_SPIN_FRAME_SOLVER.items()}
IDS_BEFORE_SCHEMA_2 = [
    ("sun2021", {}, "d03808a15b76fc09"),
    ("sun2021", {CTF1: 2.0, "stop.t_end_s": 0.3}, "2f5442dddf765b50"),
    ("sun2021_b", {}, "5e327949b55b2e04"),
    ("sun2021_b", {"lower_bearing.radial_clearance_m": 2.5e-4, "geometry.axial_bearing": "lower",
                   "friction.coefficient": 0.2}, "c5121477c7d13963"),
    ("sun2021_calibrated", {}, "b19800a9d88606fb"),
    ("sun2021_b", {"lower_bearing.friction_coefficient": 0.1}, "7ac21102284000f2"),
]


@pytest.mark.parametrize(("name", "over", "case_id"), IDS_BEFORE_SCHEMA_2)
def test_case_ids_are_those_of_schema_1(name, over, case_id):
    # with the step policy of that time: today's default policy is another case
    cfg = rd.load_preset(name).with_overrides({**PRE, **over})
    assert case_id_of(cfg) == case_id
    assert case_id_of(rd.load_preset(name).with_overrides(over)) != case_id


def test_the_id_covers_only_what_changes_the_numbers():
    base = rd.load_preset("sun2021_b")
    same = base.with_overrides({"output.progress_segments": 7, "output.contact_log": False,
                                "output.in_memory_mb": 1.0, "name": "other",
                                "analysis.final_window_s": 0.1})
    assert case_id_of(same) == case_id_of(base)
    for key, value in [("output.rate_hz", 20_000.0), ("machine.stations.lower.height_m", -0.5),
                       ("stop.t_end_s", 1.0), ("solver.rtol", 1e-7), ("solver.frame", "inertial"),
                       ("solver.max_step_contact_s", 1e-4)]:
        assert case_id_of(base.with_overrides({key: value})) != case_id_of(base), key


@pytest.mark.parametrize("path", sorted(SCHEMA1_FILES.glob("*.toml")), ids=lambda p: p.name)
def test_schema_1_files_load_as_their_schema_2_rewrites(path):
    """The repo's examples as they were written in schema 1 (kept here), and as they are now."""
    from rotordrop.casefile import read_case_file, split_study_sections

    old, _ = split_study_sections(read_case_file(path))
    new, _ = split_study_sections(read_case_file(ROOT / "examples" / path.name))
    assert "machine" not in old and new["schema_version"] == 2
    assert build_config(old) == build_config(new)


def test_schema_2_file_and_the_same_case_in_schema_1_keys():
    text = """
schema_version = 2
preset = "sun2021_b"
[[machine.stations]]
name = "upper"
[[machine.stations]]
name = "lower"
height_m = "-500 mm"
radial_clearance_m = "0.25 mm"
friction_coefficient = 0.2
[machine.stations.bearing]
friction_torque_coefficient = 1.5
[machine.axial]
station = "lower"
"""
    cfg = build_config(tomllib.loads(text))
    ref = rd.load_preset("sun2021_b").with_overrides({
        "rotor.lower_bearing_distance_m": 0.5, "lower_bearing.radial_clearance_m": 2.5e-4,
        "lower_bearing.friction_coefficient": 0.2, "geometry.axial_bearing": "lower",
        "lower_bearing.auxiliary_bearing": {**rd.load_preset("sun2021_b").machine.stations[0]
                                            .bearing.model_dump(), "friction_torque_coefficient": 1.5},
    })
    assert cfg == ref
    # the lower station's bearing is the preset's, merged by the station's name
    assert cfg.machine.stations[1].bearing.row == cfg.machine.stations[0].bearing.row
    back = build_config(tomllib.loads(config_to_toml(cfg)))
    assert back == cfg


def test_keys_of_both_schemas_and_every_station():
    base = rd.load_preset("sun2021_b")
    a = base.with_overrides({"friction.coefficient": 0.3})  # schema 1: both (the lower repeats it)
    b = base.with_overrides({"machine.stations.*.friction_coefficient": 0.3})
    c = base.with_overrides({"machine.stations.0.friction_coefficient": 0.3,
                             "machine.stations.lower.friction_coefficient": 0.3})
    assert a == base.with_overrides({"machine.stations.upper.friction_coefficient": 0.3})
    assert b == c and stations(a) == stations(b)  # the lower one repeats it, or has it set
    assert [s.mu for s in stations(base.with_overrides(
        {"machine.stations.upper.friction_coefficient": 0.3}))] == [0.3, 0.3]  # lower repeats it
    only = base.with_overrides({"machine.stations.upper.friction_coefficient": 0.3,
                                "machine.stations.lower.friction_coefficient": 0.1})
    assert [s.mu for s in stations(only)] == [0.3, 0.1]
    # a schema-1 key of the upper AB leaves a lower station that differs alone
    d = only.with_overrides({"friction.coefficient": 0.4})
    assert [s.mu for s in stations(d)] == [0.4, 0.1]


def test_station_names_are_the_users_everywhere():
    cfg = rd.load_preset("sun2021_b").with_overrides({
        "machine.stations.upper.name": "drive_end", "machine.stations.lower.name": "free_end",
        "stop.t_end_s": 0.01})
    assert [s.name for s in stations(cfg)] == ["drive_end", "free_end"]
    again = cfg.with_overrides({CTF1: 0.5})  # a schema-1 key keeps the names
    assert [s.name for s in again.machine.stations] == ["drive_end", "free_end"]
    assert stations(again)[1].bearing.friction_torque_coefficient == 0.5
    res = rd.simulate(cfg)
    assert list(res.dataset.station.values) == ["drive_end", "free_end"]
    assert "free_end_max_normal_force_N" in res.summary


@pytest.mark.parametrize(("over", "key", "text"), [
    ({"machine.stations.lower.radial_clearance_m": -1.0}, "machine.stations.lower.radial_clearance_m",
     "must be > 0 m"),
    ({"geometry.radial_clearance_m": -1.0}, "geometry.radial_clearance_m", "must be > 0 m"),
    ({"machine.stations.middle.radial_clearance_m": 1e-4}, "machine.stations.middle", "upper, lower"),
    ({"machine.stations.upper.radial_clearence_m": 1e-4}, "radial_clearence_m", "did you mean"),
    ({"machine.model": "C"}, "machine.model", "rigid_3dof (or A), rigid_5dof (or B)"),
    ({"machine.axial.station": "middle"}, "machine", "no such station"),
    ({"machine.stations.lower.name": "upper"}, "machine", "given 2 times"),
    ({"machine.stations.lower.height_m": 0.3}, "machine", "below the centre of mass"),
    ({"machine.stations.upper.name": "Upper AB"}, "machine.stations.0.name", "should match"),
    ({"machine.stations.upper.static_friction_coefficient": 0.05},
     "machine.stations.upper", "must be >= friction_coefficient"),
])
def test_a_bad_value_names_the_key_as_given(over, key, text):
    with pytest.raises(ConfigError) as err:
        rd.load_preset("sun2021_b").with_overrides(over)
    assert key in str(err.value) and text in str(err.value)


def test_model_rigid_3dof_takes_one_station():
    data = rd.load_preset("sun2021_b").model_dump(mode="python")
    data["machine"]["model"] = "A"
    with pytest.raises(ConfigError) as err:
        config_from_data(data)
    # model rigid_3dof has neither a second station nor the free rotor's unbalances
    assert "machine.stations" in str(err.value)
    assert "machine.rotor.static_unbalance_kg_m" in str(err.value) and "unknown key" in str(err.value)
    data["machine"]["stations"] = data["machine"]["stations"][:1]
    data["machine"]["rotor"] = rd.load_preset("sun2021").machine.rotor.model_dump()
    assert config_from_data(data).model == "rigid_3dof"  # the paper's letter is accepted


def test_a_schema_1_file_error_names_the_schema_1_key():
    with pytest.raises(ConfigError, match=r"lower_bearing\.radial_clearance_m = -1"):
        build_config({"preset": "sun2021_b", "lower_bearing": {"radial_clearance_m": -1}})
    with pytest.raises(ConfigError, match="schema_version"):
        build_config({"preset": "sun2021", "schema_version": 3})


def test_json_schema_tells_the_models_apart():
    from rotordrop.schema import case_json_schema

    schema = case_json_schema()
    machine = schema["properties"]["machine"]
    assert machine["discriminator"]["propertyName"] == "model"
    assert set(machine["discriminator"]["mapping"]) == {"rigid_3dof", "rigid_5dof", "flexible"}


def test_a_bad_station_value_is_one_message():
    """pydantic also reports the station list as too short once its bad item is left out; the
    message is the item's alone."""
    with pytest.raises(ConfigError) as err:
        rd.load_preset("sun2021").with_overrides({
            "machine.rotor.mass_kg": 0, "machine.stations.upper.bearing.row.contact_angle_rad": "95 deg"})
    assert [p[0] for p in err.value.problems] == [
        "machine.rotor.mass_kg", "machine.stations.upper.bearing.row.contact_angle_rad"]


def test_a_change_of_model_takes_the_new_models_keys():
    base = rd.load_preset("sun2021")
    v2 = base.with_overrides({"machine.rotor.center_of_mass_fixed": True, "machine.model": "B"})
    v1 = base.with_overrides({"model": "B", "rotor.center_of_mass_fixed": True})
    assert v2 == v1 and v2.machine.rotor.center_of_mass_fixed
    # back to model A: the free rotor's keys at their defaults go; set ones are refused, loudly
    assert v1.with_overrides({"machine.model": "A"}) == base
    with pytest.raises(ConfigError) as err:
        rd.load_preset("sun2021_b").with_overrides({"machine.model": "A"})
    # the free rotor's unbalances have no place in model A and go; its second station does not
    assert [p[:2] for p in err.value.problems] == [("machine.stations", ["upper", "lower"])]
    assert "2 given; allowed: at most 1" in str(err.value)
    # a file that turns its preset's model B into model A leaves the lower station out
    text = """
schema_version = 2
preset = "sun2021_b"
[machine]
model = "rigid_3dof"
[[machine.stations]]
name = "lower"
omit = true
"""
    a = build_config(tomllib.loads(text))
    assert a.model == "rigid_3dof" and [s.name for s in a.machine.stations] == ["upper"]


def test_a_packed_case_still_converts():
    """Packing caches arrays on the bearings; the conversions never compare bearing objects."""
    from rotordrop.touchdown.pack import pack_parameters

    cfg = rd.load_preset("sun2021_b").with_overrides(PRE)
    pack_parameters(cfg)
    assert case_id_of(cfg) == "5e327949b55b2e04"
    assert cfg.with_overrides({"friction.coefficient": 0.2}).machine.stations[0].mu_s == 0.2


def test_a_later_station_repeats_the_first_only_where_unset():
    base = build_config({"lower_bearing": {"friction_coefficient": 0.1}}, preset="sun2021_b")
    assert base.machine.stations[1].friction_coefficient == 0.1  # set, equal to the upper's
    swept = base.with_overrides({"friction.coefficient": 0.3})
    assert [s.mu for s in stations(swept)] == [0.3, 0.1]  # as schema 1: the set value stays
    plain = rd.load_preset("sun2021_b").with_overrides({"friction.coefficient": 0.3})
    assert plain.machine.stations[1].friction_coefficient is None
    assert [s.mu for s in stations(plain)] == [0.3, 0.3]


def test_a_schema_1_key_does_not_change_what_schema_2_keys_mean():
    cfg = build_config({"schema_version": 2, "machine": {"axial": {"station": "lower"}}},
                       preset="sun2021_b", overrides={"machine.stations.lower.radial_clearance_m": 3e-4})
    wide = {"machine.stations.upper.radial_clearance_m": 4e-4}  # the face radius follows it
    r = cfg.with_overrides(wide).machine.face_radius_m
    assert r == pytest.approx(0.0504)
    assert cfg.with_overrides({"friction.coefficient": 0.2, **wide}).machine.face_radius_m == r
    assert cfg.with_overrides({"friction.coefficient": 0.2}).machine.axial.station == "lower"
    # a later station's bearing key: the station gets its own copy of the first's bearing
    own = cfg.with_overrides({"machine.stations.lower.bearing.friction_torque_coefficient": 0.7})
    assert [s.bearing.friction_torque_coefficient for s in stations(own)] == [0.1, 0.7]
    assert stations(own)[1].bearing.row == stations(own)[0].bearing.row


def test_overrides_of_both_schemas_mean_the_same_on_every_path():
    over = {"machine.stations.upper.friction_coefficient": 0.2, "friction.coefficient": 0.3}
    a = rd.load_preset("sun2021_b").with_overrides(over)
    b = build_config(rd.load_preset("sun2021_b").model_dump(), overrides=over)
    assert a == b and [s.mu for s in stations(a)] == [0.2, 0.2]  # schema 1 first, then 2


def test_a_file_listing_one_station_keeps_the_others():
    text = """
schema_version = 2
preset = "sun2021_b"
[[machine.stations]]
name = "lower"
friction_coefficient = 0.2
"""
    cfg = build_config(tomllib.loads(text))
    assert [(s.name, s.mu) for s in stations(cfg)] == [("upper", 0.1), ("lower", 0.2)]
    with pytest.raises(ConfigError, match=r"machine\.stations\.lower\.omit"):
        build_config(tomllib.loads(text + 'omit = "yes"\n'))


def test_a_translated_schema_1_key_is_named_as_given():
    with pytest.raises(ConfigError) as err:
        rd.load_preset("sun2021").with_overrides({"friction.coefficient": -0.2})
    assert err.value.problems[0][0] == "friction.coefficient"


def test_a_lower_static_coefficient_below_its_mu_is_its_mu_as_in_schema_1():
    from rotordrop.sweep import SweepSpec
    from rotordrop.sweep.spec import expand

    cfg = rd.load_preset("sun2021_b").with_overrides({"lower_bearing.static_friction_coefficient": 0.05})
    assert stations(cfg)[1].mu_s == 0.1
    base = build_config({"lower_bearing": {"static_friction_coefficient": 0.3}}, preset="sun2021_b")
    assert len(expand(base, SweepSpec(grid={"friction.coefficient": [0.1, 0.2, 0.4]}))) == 3
    low = build_config({"lower_bearing": {"static_friction_coefficient": 0.05}}, preset="sun2021_b")
    assert stations(low.with_overrides({"lower_bearing.friction_coefficient": 0.05}))[1].mu_s == 0.05


def test_schema_1_keys_apply_in_their_order_as_in_schema_1():
    from rotordrop.sweep import SweepSpec
    from rotordrop.sweep.spec import expand

    b = rd.load_preset("sun2021_b")
    off = b.with_overrides({"lower_bearing.enabled": False, "lower_bearing.radial_clearance_m": 2e-4})
    assert len(off.machine.stations) == 1
    grid = {"lower_bearing.enabled": [True, False], "lower_bearing.radial_clearance_m": [1.9e-4, 2.5e-4]}
    assert len(expand(b, SweepSpec(grid=grid))) == 4
    table = {**b.machine.stations[0].bearing.model_dump(), "friction_torque_coefficient": 0.1}
    own = b.with_overrides({"lower_bearing.auxiliary_bearing": table})
    late = own.with_overrides({"lower_bearing.auxiliary_bearing.friction_torque_coefficient": 0.5,
                               "lower_bearing.auxiliary_bearing": table})
    assert stations(late)[1].bearing.friction_torque_coefficient == 0.1  # the later key wins


def test_a_merged_bearing_is_the_stations_own():
    text = """
schema_version = 2
preset = "sun2021_b"
[[machine.stations]]
name = "lower"
[machine.stations.bearing]
friction_torque_coefficient = 0.5
"""
    cfg = build_config(tomllib.loads(text), overrides={"machine.stations.lower.bearing.row.n_balls": 40})
    assert [s.bearing.row.n_balls for s in stations(cfg)] == [32, 40]
    assert [s.bearing.friction_torque_coefficient for s in stations(cfg)] == [0.1, 0.5]


@pytest.mark.parametrize(("text", "fragment"), [
    ('[[machine.stations]]\nname = "lower"\nradial_clearance_m = 3e-4\n'
     '[[machine.stations]]\nname = "lower"\nfriction_coefficient = 0.2\n', "given 2 times"),
    ('[machine]\nmodel = "rigid_3dof"\n[machine.rotor]\nstatic_unbalance_kg_m = 0.007\n'
     '[[machine.stations]]\nname = "lower"\nomit = true\n', "static_unbalance_kg_m = 0.007: unknown key"),
    ('[machine]\nmodel = ["rigid_3dof"]\n', "machine"),
    ('[[machine.stations]]\nname = ["a"]\nheight_m = -0.5\n', "machine.stations"),
])
def test_a_schema_2_file_that_says_too_much_or_the_wrong_thing_is_refused(text, fragment):
    with pytest.raises(ConfigError, match=fragment):
        build_config(tomllib.loads('schema_version = 2\npreset = "sun2021_b"\n' + text))


def test_station_names_are_part_of_a_case_id():
    b = rd.load_preset("sun2021_b")
    assert case_id_of(b.with_overrides({"machine.stations.lower.name": "bottom"})) != case_id_of(b)


def _random_schema1_overrides(rng) -> dict:
    """A random set of schema-1 keys of a two-AB case, as a study or a case file might set."""
    over: dict = {}
    pick = rng.random
    if pick() < 0.5:
        over["friction.coefficient"] = float(rng.uniform(0.05, 0.3))
    if pick() < 0.3:
        over["friction.static_coefficient"] = float(rng.uniform(0.3, 0.5))
    for key, low, high in [("lower_bearing.radial_clearance_m", 1e-4, 4e-4),
                           ("lower_bearing.friction_coefficient", 0.05, 0.3),
                           ("lower_bearing.static_friction_coefficient", 0.0, 0.5),
                           ("lower_bearing.damping_coefficient_s", 0.0, 3e-5),
                           ("geometry.radial_clearance_m", 1e-4, 4e-4),
                           ("geometry.face_radius_m", 0.04, 0.06),
                           ("damping.coefficient_s", 0.0, 3e-5),
                           ("rotor.lower_bearing_distance_m", 0.2, 0.9),
                           ("auxiliary_bearing.friction_torque_coefficient", 0.05, 2.0)]:
        if pick() < 0.3:
            over[key] = float(rng.uniform(low, high))
    if pick() < 0.3:
        over["lower_bearing.auxiliary_bearing"] = {
            **rd.load_preset("sun2021").machine.stations[0].bearing.model_dump(),
            "friction_torque_coefficient": float(rng.uniform(0.05, 2.0))}
    if pick() < 0.3:
        over["geometry.axial_bearing"] = "lower"
    return over


@pytest.mark.parametrize("seed", range(40))
def test_random_schema_1_cases_mean_the_same_on_every_path(seed):
    """Property over random schema-1 cases: the case built from a schema-1 file, the preset
    with the same keys as overrides, and the case read back from its schema-2 TOML are one
    case; its schema-1 form gives it back; a schema-1 key then set on it moves what it moved in
    schema 1 (the lower AB's value only where that one is unset)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    over = _random_schema1_overrides(rng)
    case1 = {"preset": "sun2021_b"}
    for key, value in over.items():
        node = case1
        *head, leaf = key.split(".")
        for part in head:
            node = node.setdefault(part, {})
        node[leaf] = value
    from rotordrop.casefile import ConfigError as Refused

    try:
        from_file = build_config(case1)
    except Refused:
        with pytest.raises(Refused):
            rd.load_preset("sun2021_b").with_overrides(over)
        return
    assert rd.load_preset("sun2021_b").with_overrides(over) == from_file
    assert build_config(tomllib.loads(config_to_toml(from_file))) == from_file
    assert config_from_data(downgrade(from_file)) == from_file
    mu = float(rng.uniform(0.05, 0.3))
    moved = stations(from_file.with_overrides({"friction.coefficient": mu}))
    lower_mu = from_file.machine.stations[1].friction_coefficient
    assert moved[0].mu == mu and moved[1].mu == (mu if lower_mu is None else lower_mu)
