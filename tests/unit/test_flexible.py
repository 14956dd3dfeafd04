"""Model flexible (model.md §13): a finite-element rotor, reduced by Craig–Bampton, on model B's
kernels and stations. The rigid limit against rigid_5dof, the energy balance with the shaft's
strain energy and damping, the convergence in the retained modes, its run files, its inputs."""

from __future__ import annotations

import numpy as np
import pytest

import rotordrop as rd
from rotordrop import fe
from rotordrop.casefile import ConfigError
from rotordrop.config import Config

ross = pytest.importorskip("ross", reason="the FE extra (pip install rotordrop[fe])")


def _fe_rotor(stiffness: float = 1.0) -> fe.FERotor:
    from rotordrop.models.flexible.example import example_shaft

    return example_shaft(stiffness)


def _case(path, n_modes: int = 4, t_end: float = 0.05, **over) -> Config:
    from rotordrop.models.flexible.example import case_on_sun2021_b

    return case_on_sun2021_b(path, n_modes, **{"stop.t_end_s": t_end, **over})


@pytest.fixture(scope="module")
def stiff(tmp_path_factory):
    return fe.save_npz(_fe_rotor(1e5), tmp_path_factory.mktemp("fe") / "stiff.npz")


@pytest.fixture(scope="module")
def steel(tmp_path_factory):
    return fe.save_npz(_fe_rotor(1.0), tmp_path_factory.mktemp("fe") / "steel.npz")


def _rigid_of(cfg: Config) -> Config:
    from rotordrop.models.flexible.example import rigid_counterpart

    return rigid_counterpart(cfg)


@pytest.mark.parametrize("n_modes", [0, 2])
def test_a_very_stiff_shaft_reproduces_the_rigid_rotor(stiff, n_modes):
    # At rtol / 10: at the preset's tolerance a grazing contact at the lower station, and the
    # cylinder friction after it (3 %), turn on the last bits of ROSS's mass matrix, which its
    # assembly sums in an order that changes with PYTHONHASHSEED (seen: 145.3 J or 150.1 J by
    # the seed, the rigid rotor 145.1 J); at rtol / 10 every seed agrees to 0.4 %.
    case = _case(stiff, n_modes)
    case = case.with_overrides({"solver.rtol": case.solver.rtol / 10})
    flex = rd.simulate(case)
    rigid = rd.simulate(_rigid_of(case))
    f, r = flex.summary, rigid.summary
    assert f["valid_result"] and r["valid_result"], (f["invalid_reasons"], r["invalid_reasons"])
    assert f["n_radial_contacts"] == r["n_radial_contacts"] > 5
    assert f["first_radial_contact_s"] == pytest.approx(r["first_radial_contact_s"], rel=1e-5)
    for key in ("max_normal_force_N", "energy_ring_friction_J", "energy_cylinder_friction_J",
                "max_radial_deflection_m"):
        assert f[key] == pytest.approx(r[key], rel=0.01), key


def test_the_energy_balance_holds_with_the_shafts_strain_and_damping(steel):
    res = rd.simulate(_case(steel, 4, t_end=0.1, **{
        "machine.rotor.shaft_damping_ratio": 0.02}))
    s = res.summary
    assert s["valid_result"], s["invalid_reasons"]
    assert float(res.dataset["energy_shaft_damping"].values[-1]) > 0.0
    # A flexible shaft takes its first impacts softer than the rigid body.
    rigid = rd.simulate(_rigid_of(_case(steel, 4, t_end=0.1)))
    first = [float(v) for v in (s["max_normal_force_by_window_N"][0],
                                rigid.summary["max_normal_force_by_window_N"][0])]
    assert first[0] < 0.8 * first[1]


def test_the_first_impact_converges_with_the_retained_modes(steel):
    # The first impact's peak force with 4, 16 and all 24 interior modes of this coarse mesh
    # (measured: 15.5, 11.0 and 11.1 kN; 12 modes give 10.2 kN, model.md §13): an impact
    # excites the shaft's modes up to the contact's frequency (kHz), so the peak needs them.
    peaks = []
    for n in (4, 16, 24):
        res = rd.simulate(_case(steel, n, t_end=0.012))
        assert res.summary["valid_result"], res.summary["invalid_reasons"]
        peaks.append(res.summary["max_normal_force_N"])
    assert peaks[1] == pytest.approx(peaks[2], rel=0.02)
    assert abs(peaks[0] - peaks[2]) > 0.2 * peaks[2]  # too few modes: a harder impact


def test_run_file_report_and_the_stations_journal_points(steel, tmp_path):
    res = rd.simulate(_case(steel, 2, t_end=0.03))
    back = rd.load_result(rd.save_result(res, tmp_path / "flex.nc"))
    ds = back.dataset
    assert list(ds.station.values) == ["upper", "lower"]
    assert {"modal_amplitude_0", "modal_rate_1", "vx_lower", "energy_shaft_damping"} <= set(
        ds.variables)
    assert "x0" not in ds.variables and "tilt_x" not in ds.variables
    assert np.max(np.hypot(ds.x.values[:, 0], ds.y.values[:, 0])) > 0.9 * 0.19e-3
    from rotordrop.analysis.report import run_report_html

    assert "data:image/png;base64," in run_report_html(back)


def test_stations_must_sit_at_nodes(steel):
    cfg = _case(steel).with_overrides({"machine.stations.upper.height_m": 0.6})
    with pytest.raises(ConfigError, match="no node there"):
        rd.simulate(cfg)


def test_the_deflected_shape_is_the_reduced_coordinates_mapped_back(steel):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotordrop.analysis.plots import PLOT_KINDS
    from rotordrop.models.flexible.pack import reduced

    cfg = _case(steel, 4, t_end=0.02)
    res = rd.simulate(cfg)
    ax = PLOT_KINDS["shaft"](res)
    shape, envelope = ax.lines[0], ax.lines[1]
    # At the stations' nodes the shape is the journal point's |x, y| at that sample (the
    # boundary coordinates are the points themselves).
    t = float(shape.get_label().split("t = ")[1].split(" s")[0])
    i = int(np.argmin(np.abs(res.dataset["time"].values - t)))
    r_up = np.hypot(res.dataset["x"].values[i, 0], res.dataset["y"].values[i, 0])
    assert shape.get_ydata()[5] == pytest.approx(r_up * 1e3, rel=1e-6)  # node 5: upper AB
    assert np.all(envelope.get_ydata() >= shape.get_ydata() - 1e-12)
    assert len(shape.get_xdata()) == 7 and reduced(cfg).n == 8
    plt.close(ax.figure)


# Two AMB planes at the disks' nodes (±0.25 m) and a thrust AMB that keeps the rotor off its end
# face, so that the spin stays at Ω(0) while it is levitated.
AMB = {"planes": [{"name": "top", "height_m": 0.25, "stiffness_N_per_m": 2e6,
                   "damping_N_s_per_m": 2e3},
                  {"name": "bottom", "height_m": -0.25, "stiffness_N_per_m": 2e6,
                   "damping_N_s_per_m": 2e3}],
       "failure_time_s": 1.0, "axial_stiffness_N_per_m": 1e7, "axial_damping_N_s_per_m": 1e4}


@pytest.mark.parametrize("speed", [300.0, 523.6, 900.0])  # below, at and above sun2021's speed
def test_the_unbalance_response_on_linear_amb_planes_is_rosss(steel, speed):
    # The compiled kernel, levitated on linear AMB planes from the closed-form orbit, against
    # ROSS's own frequency response of the same rotor on the same linear bearings (ROSS's
    # unbalance response: the full 7-node model, no reduction). The unbalance is a tenth of
    # the example's, so that the orbit stays inside the clearance at every speed.
    from rotordrop.models.flexible.example import UNBALANCE
    from rotordrop.models.flexible.pack import reduced

    unb = [{**u, "unbalance_kg_m": 0.1 * u["unbalance_kg_m"]} for u in UNBALANCE]
    cfg = _case(steel, 16, t_end=0.03, **{"machine.amb": AMB, "machine.rotor.unbalance": unb,
                                          "initial_state.spin_speed_rad_s": speed})
    res = rd.simulate(cfg)
    assert res.summary["valid_result"], res.summary["invalid_reasons"]
    assert res.summary["n_radial_contacts"] == 0
    ds = res.dataset
    red = reduced(cfg)
    q = np.column_stack([ds.x.values[:, 0], ds.y.values[:, 0], ds.x.values[:, 1],
                         ds.y.values[:, 1], *(ds[f"modal_amplitude_{j}"].values
                                              for j in range(red.n - 4))])
    sim = np.abs(red.T[0::4] @ q.T).max(axis=1)  # every node's largest |x| over the run

    k, c = 2e6, 2e3
    rotor = ross.Rotor(*_ross_parts(), [ross.BearingElement(n=n, kxx=k, kyy=k, cxx=c, cyy=c)
                                        for n in (2, 4)])
    resp = rotor.run_unbalance_response(
        node=[u["node"] for u in unb], unbalance_magnitude=[u["unbalance_kg_m"] for u in unb],
        unbalance_phase=[u.get("phase_rad", 0.0) for u in unb], frequency=np.array([speed]))
    theirs = np.abs(resp.forced_resp[0::6, 0])  # x of every node
    big = theirs > 0.01 * theirs.max()  # the nodes that move (not one near a nodal point)
    np.testing.assert_allclose(sim[big], theirs[big], rtol=0.01)
    assert big[1] and big[5] and big.sum() >= 5  # both stations among them


def _ross_parts():
    """The example shaft's elements and disks, as example_shaft builds them."""
    from rotordrop.models.flexible import example

    return example.ross_elements(1.0)


def test_a_horizontal_rotor_rests_sagged_on_pid_ambs_then_drops(steel):
    # Horizontal, levitated on PID planes: the integrators carry the weight, the planes' nodes
    # sit at 0 and the shaft sags between and beyond them (the closed-form statics); the run
    # holds that rest until the AMBs fail, then the rotor falls onto its ABs with the energy
    # balance and every check intact.
    from rotordrop.models.flexible.amb import static_deflection
    from rotordrop.models.flexible.pack import amb_nodes, reduced

    planes = [{**pl, "integral_gain_N_per_m_s": 4e7} for pl in AMB["planes"]]
    cfg = _case(steel, 8, t_end=0.06, **{
        "machine.amb": {**AMB, "planes": planes, "failure_time_s": 0.02},
        "machine.rotor.unbalance": [], "machine.gravity_direction": [0.0, -1.0, 0.0]})
    red = reduced(cfg)
    qs, b = static_deflection(cfg)
    for node in amb_nodes(cfg):
        np.testing.assert_allclose(red.node_displacement(node) @ qs, 0.0, atol=1e-15)
    weight = cfg.machine.rotor.mass_kg * 9.81
    assert sum(by for _, by in b) == pytest.approx(weight, rel=1e-9)  # the planes carry it
    assert qs[1] < 0.0 and qs[3] < 0.0  # the overhung stations sag below the planes' line
    # Two PD planes feeding the lever rule's shares forward rest in the same shape: with two
    # planes the shares are the statics' own (both laws hold the planes' nodes at 0).
    pd = cfg.with_overrides({"machine.amb": {**AMB, "failure_time_s": 0.02}})
    qs_pd, b_pd = static_deflection(pd)
    np.testing.assert_allclose(qs_pd, qs, rtol=0, atol=1e-9 * np.abs(qs).max())
    np.testing.assert_allclose(b_pd, b, rtol=1e-9, atol=1e-9 * weight)
    res = rd.simulate(cfg)
    s = res.summary
    assert s["valid_result"], s["invalid_reasons"]
    ds = res.dataset
    t = ds.time.values
    before = t < 0.02
    np.testing.assert_allclose(ds.y.values[before, 0], qs[1], rtol=1e-6)  # at rest
    assert s["first_radial_contact_s"] > 0.02 and s["n_radial_contacts"] > 0
    assert float(ds.y.values[-1, 0]) < -0.9 * 0.19e-3  # down on the lower side of the gap


def test_a_drag_slows_the_levitated_flexible_rotors_spin_as_its_law_says(steel):
    # Levitated (thrust AMB on, no contact): the spin obeys J_p Ω̇ = −c_1 Ω alone, and the
    # drag's energy enters the balance.
    c1 = 0.05
    cfg = _case(steel, 4, t_end=0.05, **{"machine.amb": AMB, "machine.drag.linear_N_m_s": c1})
    res = rd.simulate(cfg)
    s = res.summary
    assert s["valid_result"], s["invalid_reasons"]
    ds = res.dataset
    om0 = cfg.initial_state.spin_speed_rad_s
    jp = cfg.machine.rotor.polar_inertia_kg_m2
    np.testing.assert_allclose(ds.spin_speed.values, om0 * np.exp(-c1 / jp * ds.time.values),
                               rtol=1e-6)
    assert float(ds.energy_drag.values[-1]) > 0.0


def test_the_preset_converges_from_16_to_32_modes_over_its_first_impacts():
    # sun2021_flexible (shipped matrices, no ROSS needed): over the first 30 ms (four impacts)
    # every metric moves < 1 % from the preset's 16 fixed-interface modes to 32 (measured: at
    # most 0.28 %, the shaft's bending; the peak 0.009 %), and 8 modes are not enough (the
    # peak 3.7 % high, an impact fewer). Later impacts depend on every perturbation of the
    # earlier ones (model.md §13.1), so the window is the first impacts'.
    keys = ("first_radial_contact_s", "max_normal_force_N", "energy_ring_friction_J",
            "energy_cylinder_friction_J", "max_radial_deflection_m", "max_shaft_bending_m")
    out = {}
    for n in (8, 16, 32):
        cfg = rd.load_preset("sun2021_flexible").with_overrides(
            {"stop.t_end_s": 0.03, "machine.rotor.n_modes": n})
        s = rd.simulate(cfg).summary
        assert s["valid_result"], s["invalid_reasons"]
        out[n] = s
    assert out[16]["n_radial_contacts"] == out[32]["n_radial_contacts"] >= 4
    for key in keys:
        assert out[16][key] == pytest.approx(out[32][key], rel=0.01), key
    assert out[8]["max_normal_force_N"] > 1.02 * out[32]["max_normal_force_N"]
    # and the shaft matters: the rigid counterpart (sun2021_b) hits far harder
    rigid = rd.simulate(rd.load_preset("sun2021_b").with_overrides({"stop.t_end_s": 0.03}))
    assert rigid.summary["max_normal_force_N"] > 3.0 * out[32]["max_normal_force_N"]


def test_the_preset_is_sun2021_bs_rotor_made_flexible():
    from rotordrop.fe import load
    from rotordrop.models.flexible.pack import rigid_equivalent

    flex = rd.load_preset("sun2021_flexible")
    b = rd.load_preset("sun2021_b")
    rot = load(flex.machine.rotor.finite_elements)
    assert rot.mass_kg == pytest.approx(b.machine.rotor.mass_kg, rel=1e-9)
    assert rot.polar_inertia_kg_m2 == pytest.approx(b.machine.rotor.polar_inertia_kg_m2, rel=1e-9)
    assert rot.transverse_inertia_kg_m2 == pytest.approx(
        b.machine.rotor.transverse_inertia_kg_m2, rel=1e-9)
    eq = rigid_equivalent(flex)
    assert eq.machine.stations == b.machine.stations
    from rotordrop.models.flexible.example import rigid_counterpart

    rc = rigid_counterpart(flex).machine.rotor
    assert rc.static_unbalance_kg_m == pytest.approx(b.machine.rotor.static_unbalance_kg_m)
    assert rc.couple_unbalance_kg_m2 == pytest.approx(b.machine.rotor.couple_unbalance_kg_m2)


def test_the_shipped_preset_matrices_are_what_the_design_script_builds():
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).parents[2]
    out = subprocess.run([sys.executable, str(root / "scripts" / "flexible_preset.py"), "--check"],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "as built" in out.stdout and "J_d 45.000000" in out.stdout


def test_shaft_metrics_and_node_displacements_read_the_same_shape(steel, tmp_path):
    from rotordrop.analysis.shaft import bending, node_displacements
    from rotordrop.models.flexible.pack import reduced

    cfg = _case(steel, 4, t_end=0.02, **{"analysis.shaft_nodes": [3, 5]})
    res = rd.simulate(cfg)
    s = res.summary
    nd = node_displacements(res)
    assert list(nd.node.values) == [3, 5]
    r = np.hypot(nd.x.values, nd.y.values)
    assert s["max_shaft_deflection_node_3_m"] == pytest.approx(r[:, 0].max(), rel=1e-12)
    # node 5 is the upper station: its displacement is the journal point the run file holds
    np.testing.assert_allclose(nd.x.values[:, 1], res.dataset.x.values[:, 0], rtol=1e-12,
                               atol=1e-18)
    every = node_displacements(res, nodes=range(7))
    r_all = np.hypot(every.x.values, every.y.values)
    assert s["max_shaft_deflection_m"] == pytest.approx(r_all.max(), rel=1e-12)
    assert s["max_shaft_deflection_node"] == int(np.argmax(r_all.max(axis=0)))
    # bending: zero for a rigid motion, and what the run's elastic shape has
    z = np.asarray(every.height.values)
    rigid = np.zeros((1, 7, 2))
    rigid[0, :, 0] = 1e-4 + 2e-4 * z
    assert np.abs(bending(rigid, z, (5, 1))).max() < 1e-18
    b = bending(np.stack([every.x.values, every.y.values], axis=-1), z, (5, 1))
    assert s["max_shaft_bending_m"] == pytest.approx(b.max(), rel=1e-12)
    assert 0.0 < s["max_shaft_bending_m"] < s["max_shaft_deflection_m"]
    assert reduced(cfg).n == 8
    with pytest.raises(ConfigError, match=r"analysis\.shaft_nodes"):
        rd.simulate(_case(steel, 4, **{"analysis.shaft_nodes": [7]}))
    with pytest.raises(Exception, match="only model flexible"):
        rd.load_preset("sun2021_b").with_overrides({"analysis.shaft_nodes": [1]})


def test_the_cli_draws_the_shape_at_a_chosen_time(steel, tmp_path):
    from typer.testing import CliRunner

    from rotordrop.cli import app

    run = rd.save_result(rd.simulate(_case(steel, 2, t_end=0.02)), tmp_path / "f.nc")
    cli = CliRunner()
    out = cli.invoke(app, ["plot", str(run), "--kind", "shaft", "--at", "0.01", "-o",
                           str(tmp_path / "s.png")])
    assert out.exit_code == 0, out.output
    assert (tmp_path / "s.png").stat().st_size > 1000
    bad = cli.invoke(app, ["plot", str(run), "--kind", "shaft", "--at", "5", "-o",
                           str(tmp_path / "t.png")])
    assert bad.exit_code == 2 and "--at = 5" in bad.output and not (tmp_path / "t.png").exists()
    wrong = cli.invoke(app, ["plot", str(run), "--kind", "orbit", "--at", "0.01", "-o",
                             str(tmp_path / "u.png")])
    assert wrong.exit_code == 2 and "only with --kind shaft" in wrong.output


def test_the_levitated_run_follows_the_closed_form_rest_and_orbit():
    # Horizontal, PID planes, the preset's unbalance, a spin angle at the start: every node's
    # x, y and both planes' integrators over 20 ms against Eq. 13.3's q_s + Re(Q e^{iΩt}) and
    # −b/k_i + Re(T_j Q e^{iΩt}/(iΩ)); the energy balance closes on the AMBs' work.
    from rotordrop.analysis.invariants import energy_balance
    from rotordrop.analysis.shaft import node_displacements
    from rotordrop.models.flexible.amb import static_deflection, synchronous_orbit
    from rotordrop.models.flexible.pack import amb_nodes, reduced

    pre = rd.load_preset("sun2021_flexible")
    a = pre.machine.rotor.unbalance[1]  # a disk's node
    z = 0.41279954557763  # its height (a node's: the design put one there)
    planes = [{"name": n, "height_m": h, "stiffness_N_per_m": 3e6, "damping_N_s_per_m": 3e3,
               "integral_gain_N_per_m_s": 5e7} for n, h in (("top", z), ("bottom", -z))]
    cfg = pre.with_overrides({
        "machine.rotor.n_modes": 8, "stop.t_end_s": 0.02,
        "machine.gravity_direction": [0.0, -1.0, 0.0], "initial_state.spin_angle_rad": 0.7,
        "machine.amb": {"planes": planes, "failure_time_s": 1.0,
                        "axial_stiffness_N_per_m": 1e7, "axial_damping_N_s_per_m": 1e4},
        "solver.rtol": 1e-9})
    res = rd.simulate(cfg)
    assert res.summary["valid_result"], res.summary["invalid_reasons"]
    assert res.summary["n_radial_contacts"] == 0
    red = reduced(cfg)
    qs, b = static_deflection(cfg)
    Q = synchronous_orbit(cfg)
    om = cfg.initial_state.spin_speed_rad_s
    nd = node_displacements(res, nodes=range(19))
    t = nd.time.values
    want = qs[:, None] + (Q[:, None] * np.exp(1j * om * t)).real  # reduced coordinates
    u = red.T @ want
    scale = np.abs(Q).max()
    np.testing.assert_allclose(nd.x.values, u[0::4].T, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(nd.y.values, u[1::4].T, rtol=0, atol=1e-6 * scale)
    assert np.ptp(nd.x.values[:, a.node]) > 1e-7  # the unbalance orbit is there to be seen
    ki = planes[0]["integral_gain_N_per_m_s"]
    for j, node in enumerate(amb_nodes(cfg)):
        W = red.node_displacement(node) @ Q
        for axis, c in ((0, "x"), (1, "y")):
            expect = -b[j][axis] / ki + (W[axis] * np.exp(1j * om * t) / (1j * om)).real
            got = res.dataset[f"amb_integral_{c}_{j}"].values
            np.testing.assert_allclose(got, expect, rtol=0,
                                       atol=1e-6 * np.abs(expect).max())
    residual, _ = energy_balance(res.dataset, cfg)
    work = abs(float(res.dataset["work_amb"].values[-1]))
    assert work > 0.01 and np.abs(residual).max() < 1e-4 * work


def test_amb_planes_must_sit_at_two_nodes_of_their_own(steel):
    planes = [{**AMB["planes"][0]}, {**AMB["planes"][1], "height_m": 0.2500004}]
    with pytest.raises(ConfigError, match="a node of its own"):
        rd.simulate(_case(steel, 2, **{"machine.amb": {**AMB, "planes": planes}}))
    planes = [{**AMB["planes"][0]}, {**AMB["planes"][1], "height_m": -0.3}]
    with pytest.raises(ConfigError, match=r"bottom\.height_m.*no node there"):
        rd.simulate(_case(steel, 2, **{"machine.amb": {**AMB, "planes": planes}}))


def test_finite_elements_that_cannot_be_read_are_the_cases_error(tmp_path):
    for source, why in ((str(tmp_path / "none.npz"), "FileNotFoundError"),
                        ("rotordrop.no_such_module:f", "ModuleNotFoundError"),
                        ("rotordrop.fe:no_such_builder", "AttributeError")):
        cfg = rd.load_preset("sun2021_flexible").with_overrides(
            {"machine.rotor.finite_elements": source, "stop.t_end_s": 0.001})
        with pytest.raises(ConfigError, match=rf"machine\.rotor\.finite_elements.*{why}"):
            rd.simulate(cfg)
