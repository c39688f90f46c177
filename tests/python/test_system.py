"""The bearing inside a system: bearing.fmu carrying the journal of rotor.fmu, coupled by
target/fmu/bearing_rotor.ssp (built by `cargo run -p bearing-packaging -- system`;
scripts/test.sh does), run by the example's runner (system_runner.py) on fmpy.

What it shows: the coupled run is stable and converges as the communication step
shrinks; with no unbalance and no defect the journal settles at the bearing's own static
equilibrium under the rotor's static load; the envelope spectrum of the disk acceleration shows
the BPFI line; bad wiring gives a clear error, not a silent zero.
"""

import re
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from fmpy.validation import validate_fmu

import system_runner
from conftest import (STATIC, STATIC_AT_REST, STATIC_RECORD, assert_settled_at_the_bearings_equilibrium,
                      envelope_spectrum, relative_difference, with_ssd)
from system_runner import WiringError

CWRU_SPEED = 1797.0 * np.pi / 30.0  # rad/s
FS = 12000.0  # Hz, the CWRU sampling rate


@pytest.fixture(scope="session")
def fmus(ssp_path, tmp_path_factory):
    """The two FMUs exactly as the .ssp carries them."""
    directory = tmp_path_factory.mktemp("ssp_resources")
    with zipfile.ZipFile(ssp_path) as z:
        return {name: z.extract(f"resources/{name}.fmu", directory) for name in ("bearing", "rotor")}


# --- the rotor FMU on its own --------------------------------------------------------------------


def test_rotor_fmu_validates_and_carries_the_static_load_alone(fmus):
    assert validate_fmu(fmus["rotor"]) == []
    # Journal held at 0, no unbalance: the shaft hands the journal exactly the static load.
    r = simulate_fmu(fmus["rotor"], stop_time=0.05, output_interval=1 / FS,
                     start_values={"unbalance_mass": 0.0, "static_load_y": -40.0})
    assert np.max(np.abs(r["journal_force_x"] - 300.0)) < 1e-6
    assert np.max(np.abs(r["journal_force_y"] + 40.0)) < 1e-6
    # With unbalance, the disk orbits at the shaft speed: the force swings by about the
    # unbalance force m_u e_u w^2 = 1.3e-3 * 0.05 * 188.18^2 = 2.30 N, amplified by the stiff-rotor
    # factor 1 / (1 - (w/w_n)^2) = 1.018 (journal held).
    r = simulate_fmu(fmus["rotor"], stop_time=0.4, output_interval=1 / FS)
    tail = r[r["time"] >= 0.3]
    swing = (tail["journal_force_x"].max() - tail["journal_force_x"].min()) / 2
    expected = 1.3e-3 * 0.05 * CWRU_SPEED**2 / (1 - (CWRU_SPEED / (2 * np.pi * 225.079)) ** 2)
    assert abs(swing - expected) < 0.01 * expected, (swing, expected)


# --- the system, as fmpy's own simulate_ssp runs it ----------------------------------------------


def test_plain_fmpy_simulate_ssp_ignores_the_bindings_and_feeds_a_bound_input_a_force(ssp_path):
    """The .ssp is valid SSP 1.0 (fmpy's read_ssd validates it against the schema), but fmpy
    0.3.32's simulate_ssp applies no ParameterBinding and feeds an input without a connection from
    the previous input's source: the bearing's bound shaft_speed and defect_width get
    rotor.journal_force_y, which the bearing refuses as a defect width (-3.4e-15 "m" < 0) at the
    first step. This is why the example has its own runner; the test pins that behaviour so a
    fixed fmpy is noticed."""
    read_ssd(ssp_path)
    with pytest.raises(FMICallException):
        simulate_ssp(ssp_path, stop_time=0.01, step_size=1 / FS)


# --- the system, as the example's runner runs it -------------------------------------------------


def test_runner_applies_the_bindings_and_starts_consistent(system):
    r = system_runner.simulate(system, 1 / FS, stop_time=2 / FS)
    assert np.all(r["bearing.shaft_speed"] == CWRU_SPEED) and np.all(r["rotor.shaft_speed"] == CWRU_SPEED)
    assert np.all(r["bearing.defect_width"] == 0.1778e-3)
    # At t = 0: the rotor's force is its static load, the journal at the bearing's equilibrium
    # under it (MODEL.md section 6: x = 2.9021e-5 m), and the rotor sees that journal.
    assert r["bearing.load_x"][0] == 300.0
    assert abs(r["bearing.x"][0] - 2.9021e-5) < 1e-9
    assert r["rotor.journal_x"][0] == r["bearing.x"][0]


COMPARED = ["bearing.x", "bearing.y", "bearing.ax", "rotor.disk_x", "rotor.disk_ax",
            "rotor.journal_force_x", "rotor.journal_force_y"]


def test_coupled_run_is_stable_and_converges_as_the_communication_step_shrinks(system):
    runs = {}
    for rate in (12000, 48000, 96000):
        r = system_runner.simulate(system, 1.0 / rate, stop_time=0.2, record=COMPARED)
        assert all(np.all(np.isfinite(r[name])) for name in COMPARED)
        runs[rate] = r[:: rate // 12000]  # the common 12 kHz instants
        assert np.allclose(runs[rate]["time"], runs[12000]["time"], rtol=0, atol=1e-12)
    reference = runs[96000]
    # Stable: the journal stays within a few contact deflections of the equilibrium.
    assert np.max(np.abs(reference["bearing.x"] - 2.9021e-5)) < 5e-6
    assert np.max(np.abs(reference["bearing.y"])) < 5e-6
    print("\nmax |run - 96 kHz run| / max |96 kHz run| over 0.2 s, at the 12 kHz instants:")
    for name in COMPARED:
        d12 = relative_difference(runs[12000][name], reference[name])
        d48 = relative_difference(runs[48000][name], reference[name])
        print(f"  {name:24s} 12 kHz: {d12:.2e}   48 kHz: {d48:.2e}   (max |x| {np.max(np.abs(reference[name])):.4g})")
        assert d48 < 0.5 * d12, (name, d12, d48)
    # First-order coupling (inputs held over a step): 48 kHz is within a few % of 96 kHz.
    assert relative_difference(runs[48000]["bearing.x"], reference["bearing.x"]) < 3e-3
    assert relative_difference(runs[48000]["rotor.journal_force_x"], reference["rotor.journal_force_x"]) < 3e-3
    assert relative_difference(runs[48000]["bearing.ax"], reference["bearing.ax"]) < 0.1
    assert relative_difference(runs[48000]["rotor.disk_ax"], reference["rotor.disk_ax"]) < 0.1


def test_static_journal_settles_at_the_bearings_own_equilibrium_under_the_rotors_load(system, fmus):
    r = system_runner.simulate(system, 1 / FS, stop_time=0.5, parameters=STATIC_AT_REST, record=STATIC_RECORD)
    assert_settled_at_the_bearings_equilibrium(r, fmus["bearing"], "static, 0 rpm")
    # It got there from far away: the ring started at the centre, 25 um from it.
    assert r["bearing.x"][0] == 0.0


def test_static_at_speed_the_coupled_journal_moves_as_the_bearing_alone_under_the_static_load(system, fmus):
    """At 1797 rpm the balls pass (varying compliance): the journal vibrates about a mean that the
    stand-alone bearing under the same constant load shares."""
    r = system_runner.simulate(system, 1 / FS, stop_time=0.4, parameters=STATIC, record=["bearing.x", "bearing.y"])
    alone = simulate_fmu(fmus["bearing"], stop_time=0.4, output_interval=1 / FS, output=["x", "y"],
                         start_values={"load_x": 300.0, "load_y": -150.0, "defect_width": 0.0})
    tail, alone_tail = r[r["time"] >= 0.2], alone[alone["time"] >= 0.2]
    for coupled, single in (("bearing.x", "x"), ("bearing.y", "y")):
        mean, mean_alone = tail[coupled].mean(), alone_tail[single].mean()
        print(f"\n{coupled} mean at 1797 rpm: coupled {mean:.6e} m, bearing alone {mean_alone:.6e} m")
        assert abs(mean - mean_alone) < 0.01 * abs(mean_alone)


def test_envelope_spectrum_of_the_disk_acceleration_shows_the_bpfi_line(system):
    record = ["rotor.disk_ax", "bearing.bpfi"]
    defect = system_runner.simulate(system, 1 / FS, stop_time=1.2, record=record)
    healthy = system_runner.simulate(system, 1 / FS, stop_time=1.2, record=record,
                                     parameters={"bearing.defect_width": 0.0})
    bpfi = defect["bearing.bpfi"][-1]
    assert abs(bpfi - 162.78) < 0.01  # MODEL.md section 2
    band = (1000.0, 2500.0)  # around the coupled contact resonance (1.37 kHz) the impacts ring
    f, e = envelope_spectrum(defect["rotor.disk_ax"][defect["time"] >= 0.2][:12000], FS, band)
    _, e_healthy = envelope_spectrum(healthy["rotor.disk_ax"][healthy["time"] >= 0.2][:12000], FS, band)
    line = int(np.argmin(np.abs(f - bpfi)))
    around = (f > 20.0) & (f < 400.0)
    median = np.median(e[around])
    print(f"\nenvelope of disk_ax: line at {f[line]:.1f} Hz (BPFI {bpfi:.2f} Hz), {e[line]:.3e} m/s2, "
          f"{e[line] / median:.1f} x the 20-400 Hz median; healthy {e_healthy[line]:.2e} m/s2")
    assert e[line] == e[line - 5: line + 6].max(), "no local maximum at BPFI"
    assert e[line] > 5.0 * median
    assert e[line] > 100.0 * e_healthy[line]


# --- bad wiring ----------------------------------------------------------------------------------


def test_missing_connection_is_refused_by_name(ssp_path, tmp_path):
    edited = with_ssd(ssp_path, tmp_path, lambda s: re.sub(
        r'\s*<ssd:Connection startElement="rotor" startConnector="journal_force_x"[^>]*/>', "", s))
    with pytest.raises(WiringError, match=r"missing connection: bearing\.load_x \(N\) is an input of "
                                          r"resources/bearing\.fmu with no connection and no bound value"):
        system_runner.load_system(edited)
    # fmpy's own simulate_ssp: an UnboundLocalError from inside its connection resolution.
    with pytest.raises(UnboundLocalError):
        simulate_ssp(edited, stop_time=2 / FS, step_size=1 / FS)


def test_missing_connection_of_a_later_input_is_refused_where_fmpy_miswires_it(ssp_path, tmp_path):
    edited = with_ssd(ssp_path, tmp_path, lambda s: re.sub(
        r'\s*<ssd:Connection startElement="bearing" startConnector="vy"[^>]*/>', "", s))
    with pytest.raises(WiringError, match=r"missing connection: rotor\.journal_vy \(m/s\)"):
        system_runner.load_system(edited)
    # fmpy's own simulate_ssp silently feeds journal_vy from the previous input's source, bearing.vx.
    # (Without the bearing's bound connectors, which it would feed a force: see the test above.)
    for_fmpy = tmp_path / "for_fmpy"
    for_fmpy.mkdir()

    def without_bearings_bound_connectors(s):
        bearing, rotor = s.split('<ssd:Component name="rotor"')
        bearing = re.sub(r'\s*<ssd:Connector name="(shaft_speed|defect_width)" kind="input">.*?</ssd:Connector>',
                         "", bearing)
        return bearing + '<ssd:Component name="rotor"' + rotor

    edited = with_ssd(edited, for_fmpy, without_bearings_bound_connectors)
    r = simulate_ssp(edited, stop_time=20 / FS, step_size=1 / FS)
    assert np.array_equal(r["rotor.journal_vy"], r["rotor.journal_vx"])
    assert np.any(r["bearing.vy"] != r["bearing.vx"])


def test_input_left_out_of_the_ssd_entirely_is_refused(ssp_path, tmp_path):
    def drop(s):
        s = re.sub(r'\s*<ssd:Connection startElement="bearing" startConnector="vy"[^>]*/>', "", s)
        return re.sub(r'\s*<ssd:Connector name="journal_vy" kind="input">.*?</ssd:Connector>', "", s)
    with pytest.raises(WiringError, match=r"missing connection: rotor\.journal_vy"):
        system_runner.load_system(with_ssd(ssp_path, tmp_path, drop))


def test_unit_mismatch_between_the_ssd_and_the_fmu_is_refused(ssp_path, tmp_path):
    def to_mm(s):
        s = s.replace('<ssd:Connector name="x" kind="output"><ssc:Real unit="m"/>',
                      '<ssd:Connector name="x" kind="output"><ssc:Real unit="mm"/>')
        return s.replace('<ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>',
                         '<ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>\n'
                         '    <ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>')
    with pytest.raises(WiringError, match=r"unit mismatch: the SSD gives bearing\.x the unit 'mm', "
                                          r"resources/bearing\.fmu declares 'm'"):
        system_runner.load_system(with_ssd(ssp_path, tmp_path, to_mm))


def test_connection_between_different_units_is_refused(ssp_path, tmp_path):
    def crossed(s):
        return s.replace('startElement="bearing" startConnector="x" endElement="rotor" endConnector="journal_x"',
                         'startElement="bearing" startConnector="vx" endElement="rotor" endConnector="journal_x"'
                         ).replace('startElement="bearing" startConnector="vx" endElement="rotor" endConnector="journal_vx"',
                                   'startElement="bearing" startConnector="x" endElement="rotor" endConnector="journal_vx"')
    with pytest.raises(WiringError, match=r"unit mismatch in connection bearing\.vx -> rotor\.journal_x: 'm/s' vs 'm'"):
        system_runner.load_system(with_ssd(ssp_path, tmp_path, crossed))


def test_system_parameter_without_a_value_is_refused(ssp_path, tmp_path):
    edited = with_ssd(ssp_path, tmp_path, lambda s: s.replace(
        "    <ssd:Elements>",
        '    <ssd:Connectors>\n'
        '      <ssd:Connector name="shaft_speed" kind="parameter"><ssc:Real unit="rad/s"/></ssd:Connector>\n'
        "    </ssd:Connectors>\n"
        "    <ssd:Elements>", 1))
    with pytest.raises(WiringError, match=r"system parameter 'shaft_speed' has no value"):
        system_runner.load_system(edited)


def test_an_input_with_two_sources_is_refused(ssp_path, tmp_path):
    edited = with_ssd(ssp_path, tmp_path, lambda s: s.replace(
        "    </ssd:Connections>",
        '      <ssd:Connection startElement="rotor" startConnector="journal_force_y" endElement="bearing" endConnector="load_x"/>\n'
        "    </ssd:Connections>"))
    with pytest.raises(WiringError, match=r"bearing\.load_x has two sources: rotor\.journal_force_x and rotor\.journal_force_y"):
        system_runner.load_system(edited)


# --- the same system as one container FMU --------------------------------------------------------


def test_container_fmu_of_the_system_runs_and_agrees_with_the_runner(system, tmp_path):
    from container_fmu import build_container_fmu

    outputs = ["bearing.x", "bearing.y", "rotor.journal_force_x", "rotor.disk_ax"]
    results = {}
    for rate in (12000, 96000):
        path = build_container_fmu(system, 1.0 / rate, str(tmp_path / f"container_{rate}.fmu"), outputs)
        assert validate_fmu(path) == []
        results[rate] = simulate_fmu(path, stop_time=0.2, output_interval=1 / FS)
    fine = results[96000]
    runner = system_runner.simulate(system, 1 / 96000, stop_time=0.2, record=outputs)[::8]
    assert np.allclose(fine["time"], runner["time"], rtol=0, atol=1e-9)
    # Same start (the container propagates at initialization), close to the runner after 0.2 s.
    assert fine["bearing_x"][0] == runner["bearing.x"][0]
    for name in outputs:
        d = relative_difference(fine[name.replace(".", "_")], runner[name])
        print(f"\ncontainer (1/96,000 s) vs runner (1/96,000 s), {name}: {d:.2e}")
        # As far apart as the runner's own 48 and 96 kHz runs: the schemes differ by one step of delay.
        assert d < {"bearing.x": 0.01, "rotor.journal_force_x": 0.01, "rotor.disk_ax": 0.15, "bearing.y": 0.3}[name]
    # At the 12 kHz internal step the container's extra step of feedthrough delay makes the
    # coupling unstable: the journal leaves the bearing (|x| >> 0.1 mm), which the runner does not.
    assert np.max(np.abs(results[12000]["bearing_x"])) > 1e-4
