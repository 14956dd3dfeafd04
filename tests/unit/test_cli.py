"""Every command of the CLI, the bad-input table (exit 2, key named, nothing written) and Ctrl-C."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import rotordrop as rd
from rotordrop.cli import app

runner = CliRunner()
EXAMPLE = Path("examples/sun2021_ctf0.4.toml")
CTF = "auxiliary_bearing.friction_torque_coefficient"


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_params_list_and_show():
    r = invoke("params", "list")
    assert r.exit_code == 0 and "sun2021" in r.output and "Sun" in r.output
    r = invoke("params", "show", "sun2021")
    assert r.exit_code == 0
    line = next(ln for ln in r.output.splitlines()
                if ln.startswith("machine.stations.upper.radial_clearance_m"))
    assert "0.00019" in line and " m " in line and "paper" in line
    rows = json.loads(invoke("params", "show", "sun2021", "--json").output)
    assert {r["key"] for r in rows} >= {"machine.stations.upper.bearing.friction_torque_coefficient",
                                        "machine.rotor.mass_kg", "stop.t_end_s"}
    # each row names the key a schema-1 case file gives it
    by_key = {r["key"]: r for r in rows}
    assert by_key["machine.stations.upper.radial_clearance_m"]["schema_1_key"] == (
        "geometry.radial_clearance_m")


def test_params_validate_and_schema(tmp_path):
    r = invoke("params", "validate", EXAMPLE)
    assert r.exit_code == 0 and "valid" in r.output and "c_Tf = 0.4" in r.output
    r = invoke("params", "validate", EXAMPLE, "--show")
    assert r.exit_code == 0 and "friction_torque_coefficient = 0.4" in r.output
    schema = json.loads(invoke("params", "schema").output)
    assert schema["title"] == "rotordrop case file" and "machine" in schema["properties"]


def test_bearing_command():
    r = invoke("bearing", "--steps", "3", "--json")
    table = json.loads(r.output)
    assert r.exit_code == 0 and table["arrangement"] == "duplex_db"
    assert table["radial"][-1]["Fr_N"] == pytest.approx(635.754e3, rel=1e-5)


def test_simulate_writes_a_run_file_that_reads_back(tmp_path):
    out = tmp_path / "out" / "ctf2.nc"
    sj = tmp_path / "s.json"
    r = invoke("simulate", "--preset", "sun2021", "--set", f"{CTF}=2", "-o", out,
               "--summary-json", sj, "--quiet")
    assert r.exit_code == 0, r.output
    back = rd.load_result(out)
    assert back.termination == "backward_whirl"
    saved = json.loads(sj.read_text())

    def nan_as_none(v):
        if isinstance(v, list):
            return [nan_as_none(x) for x in v]
        return None if isinstance(v, float) and np.isnan(v) else v

    for k, v in back.summary.items():
        assert saved[k] == nan_as_none(v), k
    assert back.config.machine.stations[0].bearing.friction_torque_coefficient == 2.0
    assert [p.name for p in out.parent.iterdir()] == ["ctf2.nc"]  # no temporary left


def test_simulate_case_file_with_table_output(tmp_path):
    r = invoke("simulate", EXAMPLE, "--t-end", "0.02", "--set", "friction.coefficient=0.15")
    assert r.exit_code == 0, r.output
    assert "c_Tf = 0.4" in r.output and "max_normal_force_N" in r.output


def _write(tmp_path, text):
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


# (name, case-file text or None, extra CLI args, text the message must contain)
BAD = [
    ("unknown key", None, ["--set", "rotor.mass=3"], "rotor.mass"),
    ("unknown section", None, ["--set", "rotr.mass_kg=3"], "rotr"),
    ("negative mass", None, ["--set", "rotor.mass_kg=-1"], "rotor.mass_kg"),
    ("zero mass", None, ["--set", "rotor.mass_kg=0"], "rotor.mass_kg"),
    ("zero polar inertia", None, ["--set", "rotor.polar_inertia_kg_m2=0"], "rotor.polar_inertia_kg_m2"),
    ("negative transverse inertia", None, ["--set", "rotor.transverse_inertia_kg_m2=-6"],
     "rotor.transverse_inertia_kg_m2"),
    ("zero ring inertia", None, ["--set", "auxiliary_bearing.ring_inertia_kg_m2=0"],
     "auxiliary_bearing.ring_inertia_kg_m2"),
    ("zero clearance", None, ["--set", "geometry.radial_clearance_m=0"], "geometry.radial_clearance_m"),
    ("negative axial gap", None, ["--set", "geometry.axial_gap_m=-1e-4"], "geometry.axial_gap_m"),
    ("conformity 0.5", None, ["--set", "auxiliary_bearing.row.inner_conformity=0.5"],
     "auxiliary_bearing.row.inner_conformity"),
    ("conformity below 0.5", None, ["--set", "auxiliary_bearing.row.outer_conformity=0.45"],
     "auxiliary_bearing.row.outer_conformity"),
    ("contact angle 90 deg", None, ["--set", "auxiliary_bearing.row.contact_angle_rad=90 deg"],
     "auxiliary_bearing.row.contact_angle_rad"),
    ("negative contact angle", None, ["--set", "auxiliary_bearing.row.contact_angle_rad=-0.1"],
     "auxiliary_bearing.row.contact_angle_rad"),
    ("negative cTf", None, ["--set", f"{CTF}=-0.1"], CTF),
    ("negative mu", None, ["--set", "friction.coefficient=-0.2"], "friction.coefficient"),
    ("zero t_end", None, ["--t-end", "0"], "stop.t_end_s"),
    ("negative t_end", None, ["--set", "stop.t_end_s=-1"], "stop.t_end_s"),
    ("length as mass", None, ["--set", "rotor.mass_kg=5 mm"], "rotor.mass_kg"),
    ("mass as clearance", None, ["--set", "geometry.radial_clearance_m=3 kg"],
     "geometry.radial_clearance_m"),
    ("length as speed", None, ["--set", "initial_state.spin_speed_rad_s=5000 m"],
     "initial_state.spin_speed_rad_s"),
    ("nan", None, ["--set", "rotor.mass_kg=nan"], "rotor.mass_kg"),
    ("inf", None, ["--set", "damping.coefficient_s=inf"], "damping.coefficient_s"),
    ("not a quantity", None, ["--set", "rotor.mass_kg=heavy"], "rotor.mass_kg"),
    ("fractional ball count", None, ["--set", "auxiliary_bearing.row.n_balls=2.5"],
     "auxiliary_bearing.row.n_balls"),
    ("unknown arrangement", None, ["--set", "auxiliary_bearing.arrangement=triplex"],
     "auxiliary_bearing.arrangement"),
    ("negative damping", None, ["--set", "damping.coefficient_s=-1e-5"], "damping.coefficient_s"),
    ("zero rtol", None, ["--set", "solver.rtol=0"], "solver.rtol"),
    ("static below kinetic", None, ["--set", "friction.static_coefficient=0.05"], "static_coefficient"),
    ("missing preset", None, ["--preset", "nosuch"], "nosuch"),
    ("missing file", "MISSING", [], "missing.toml"),
    ("bad TOML", "rotor = [unclosed", [], "case.toml"),
    ("unknown key in file", 'preset = "sun2021"\n[rotor]\nmas_kg = 240\n', [], "rotor.mas_kg"),
    ("unknown preset in file", 'preset = "sun2020"\n', [], "sun2020"),
    ("wrong schema version", 'schema_version = 99\npreset = "sun2021"\n', [], "schema_version"),
    ("wrong unit in file", 'preset = "sun2021"\n[geometry]\naxial_gap_m = "0.1 rpm"\n', [],
     "geometry.axial_gap_m"),
    ("string where table", 'preset = "sun2021"\nrotor = "big"\n', [], "rotor"),
    ("out folder is a file", None, ["-o", "FILEDIR/run.nc"], "--output"),
]


@pytest.mark.parametrize("name, text, args, key", BAD, ids=[b[0] for b in BAD])
def test_bad_input_exits_2_names_the_key_and_writes_nothing(tmp_path, name, text, args, key):
    out = tmp_path / "out" / "run.nc"
    sj = tmp_path / "out" / "summary.json"
    argv = ["simulate"]
    if text == "MISSING":
        argv.append(tmp_path / "missing.toml")
    elif text is not None:
        argv.append(_write(tmp_path, text))
    if "FILEDIR/run.nc" in args:
        (tmp_path / "FILEDIR").write_text("a file, not a folder")
        args = [a.replace("FILEDIR", str(tmp_path / "FILEDIR")) for a in args]
        out = Path(args[-1])
    else:
        argv += ["-o", out]
    argv += [*args, "--summary-json", sj, "--quiet"]
    r = invoke(*argv)
    assert r.exit_code == 2, r.output
    assert key in r.output
    assert "Traceback" not in r.output
    assert not out.exists() and not sj.exists()
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


def test_bad_input_table_is_large_enough():
    assert len({b[0] for b in BAD}) >= 25


def test_sigint_leaves_no_run_file(tmp_path):
    out = tmp_path / "run.nc"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "rotordrop", "simulate", "--set", "stop.t_end_s=200",
         "-o", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, text=True,
    )
    # Wait until the integration runs (the progress bar has moved), then interrupt.
    deadline = time.time() + 60
    seen = ""
    while time.time() < deadline:
        ch = proc.stderr.read(1)
        if not ch:
            break
        seen += ch
        if "touchdown:" in seen and "s/s" in seen.split("touchdown:")[-1]:
            break
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, seen + err
    assert "interrupted" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, fragment", [
    (["--grid", f"{CTF}=0.1:2"], CTF),
    (["--random", "rotor.unbalance_phase_rad=beta:1:2"], "uniform:LOW:HIGH"),
    (["--grid", "rotor.mas_kg=1,2"], "rotor.mas_kg"),
    ([], "at least one --grid"),
    (["--grid", f"{CTF}=-1,0.1"], CTF),
])
def test_sweep_bad_input_exits_2_and_writes_nothing(tmp_path, args, fragment):
    out = tmp_path / "study"
    r = invoke("sweep", *args, "-o", out, "--quiet")
    assert r.exit_code == 2, r.output
    assert fragment in r.output
    assert not out.exists()


def test_sweep_command_runs_and_reports(tmp_path):
    out = tmp_path / "study"
    r = invoke("sweep", "--grid", f"{CTF}=0.1,2", "--set", "stop.t_end_s=0.05", "--serial",
               "-o", out)
    assert r.exit_code == 0, r.output
    assert "2 cases: 2 run" in r.output
    r = invoke("report", out, "-o", tmp_path / "r.html")
    assert r.exit_code == 0, r.output
    text = (tmp_path / "r.html").read_text()
    assert "rotordrop study report" in text and "data:image/png;base64," in text


def test_a_sweep_over_any_key_gets_its_figures(tmp_path):
    # Not c_Tf: the friction coefficient. The report draws the study figures against it.
    out = tmp_path / "mu"
    r = invoke("sweep", "--grid", "friction.coefficient=0.1,0.2", "--set", "stop.t_end_s=0.03",
               "--serial", "-o", out, "--quiet")
    assert r.exit_code == 0, r.output
    r = invoke("report", out, "-o", tmp_path / "r.html")
    assert r.exit_code == 0, r.output
    text = (tmp_path / "r.html").read_text()
    assert "Whirl and force against friction.coefficient" in text
    assert text.count("data:image/png;base64,") == 2
    assert "against c_Tf" not in text
