"""Case files: units, layering, error messages, TOML round trip, JSON Schema."""

import math
import tomllib

import pytest

import rotordrop as rd
from rotordrop.casefile import ConfigError, config_to_toml, parse_set_option
from rotordrop.cases import build_config
from rotordrop.schema import case_json_schema
from rotordrop.units import UnitError, si_unit_of, to_si

EXAMPLE = "examples/sun2021_ctf0.4.toml"


@pytest.mark.parametrize("key, text, si", [
    ("geometry.radial_clearance_m", "0.19 mm", 0.19e-3),
    ("initial_state.spin_speed_rad_s", "5000 rpm", 5000 * math.pi / 30),
    ("auxiliary_bearing.row.contact_angle_rad", "25 deg", math.radians(25)),
    ("rotor.unbalance_kg_m", "1 g*mm", 1e-6),
    ("rotor.mass_kg", "0.24 t", 240.0),
    ("rotor.polar_inertia_kg_m2", "5e4 kg*cm**2", 5.0),
    ("stop.t_end_s", "500 ms", 0.5),
    ("solver.stick_velocity_m_s", "1 mm/s", 1e-3),
    ("gravity_m_s2", "1 g0", 9.80665),
    ("auxiliary_bearing.row.youngs_modulus_Pa", "208 GPa", 208e9),
    ("auxiliary_bearing.row.viscosity_mm2_s", "100 cSt", 100.0),
    ("solver.output_rate_hz", "10 kHz", 1e4),
])
def test_strings_with_units_become_si(key, text, si):
    assert to_si(key, text) == pytest.approx(si, rel=1e-12)


def test_numbers_pass_through_and_plain_angle_strings_are_radians():
    assert to_si("rotor.mass_kg", 240) == 240
    assert to_si("auxiliary_bearing.row.contact_angle_rad", "0.25") == 0.25
    assert to_si("auxiliary_bearing.arrangement", "single") == "single"


@pytest.mark.parametrize("key, text, fragment", [
    ("rotor.mass_kg", "5 mm", "[length]"),
    ("geometry.radial_clearance_m", "3", "has no unit"),
    ("initial_state.spin_speed_rad_s", "fast", "not a quantity"),
])
def test_unit_errors_name_the_key(key, text, fragment):
    with pytest.raises(UnitError) as err:
        to_si(key, text)
    assert key in str(err.value) and fragment in str(err.value)


def test_suffix_table_prefers_the_longest_suffix():
    assert si_unit_of("rotor.transverse_inertia_kg_m2")[0] == "kg*m**2"
    assert si_unit_of("rotor.unbalance_kg_m")[0] == "kg*m"
    assert si_unit_of("solver.stick_velocity_m_s")[0] == "m/s"
    assert si_unit_of("initial_state.spin_speed_rad_s")[0] == "rad/s"
    assert si_unit_of("friction.coefficient") is None


def test_example_reproduces_the_preset_at_ctf_0_4():
    cfg = rd.load_config(EXAMPLE)
    ref = rd.load_preset("sun2021").with_overrides(
        {"auxiliary_bearing.friction_torque_coefficient": 0.4})
    assert cfg.name == "sun2021_ctf0.4"  # a case is named after its file ...
    unnamed = cfg.with_overrides({"name": None})  # ... and is otherwise the preset's
    assert unnamed == ref
    assert unnamed.canonical_json() == ref.canonical_json()


def test_layering_preset_file_set_python():
    case = {"preset": "sun2021", "friction": {"coefficient": 0.2}, "rotor": {"mass_kg": "250 kg"}}
    cfg = build_config(case, overrides={"friction.coefficient": 0.25})
    assert cfg.machine.stations[0].friction_coefficient == 0.25  # --set wins over the file
    assert cfg.machine.rotor.mass_kg == 250.0  # the file wins over the preset
    assert cfg.machine.rotor.journal_diameter_m == rd.load_preset("sun2021").machine.rotor.journal_diameter_m
    cfg2 = cfg.with_overrides({"friction.coefficient": 0.3})  # Python last
    assert cfg2.machine.stations[0].friction_coefficient == 0.3 and cfg2.machine.rotor.mass_kg == 250.0


def test_without_preset_the_case_must_be_complete():
    with pytest.raises(ConfigError) as err:
        build_config({"rotor": {"mass_kg": 1.0}})
    assert "rotor.polar_inertia_kg_m2" in str(err.value)
    assert "required" in str(err.value)


def test_all_problems_reported_at_once():
    with pytest.raises(ConfigError) as err:
        build_config({"preset": "sun2021"}, overrides={"rotor.mass_kg": -1, "friction.coefficient": -2})
    keys = {p[0] for p in err.value.problems}
    assert keys == {"rotor.mass_kg", "friction.coefficient"}


def test_complete_toml_round_trips_exactly(preset):
    cfg = preset.with_overrides({"auxiliary_bearing.friction_torque_coefficient": 0.37,
                                 "geometry.face_radius_m": 0.0512, "solver.rtol": 3.3e-7})
    back = build_config(tomllib.loads(config_to_toml(cfg)))
    assert back == cfg


@pytest.mark.parametrize("item, key, value", [
    ("friction.coefficient=0.2", "friction.coefficient", 0.2),
    ("geometry.radial_clearance_m=0.2 mm", "geometry.radial_clearance_m", "0.2 mm"),
    ("stop.stop_on_backward_whirl=false", "stop.stop_on_backward_whirl", False),
    ("auxiliary_bearing.arrangement=single", "auxiliary_bearing.arrangement", "single"),
    ("auxiliary_bearing.row.n_balls = 30", "auxiliary_bearing.row.n_balls", 30),
])
def test_set_option_values(item, key, value):
    assert parse_set_option(item) == (key, value)


def test_schema_accepts_unit_strings_and_preset():
    schema = case_json_schema()
    assert "sun2021" in schema["properties"]["preset"]["enum"]
    rc = schema["$defs"]["StationConfig"]["properties"]["radial_clearance_m"]
    types = {b.get("type") for b in rc["anyOf"]}
    assert {"number", "string"} <= types
    number = next(b for b in rc["anyOf"] if b.get("type") == "number")
    assert number["exclusiveMinimum"] == 0.0
