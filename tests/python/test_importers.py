"""The packaged FMUs and bearing_rotor.ssp in the importers system engineers use (importers.py):
fmpy, DNV's libcosim (libcosimpy) and NTNU's Ecos (ecospy), at the versions pinned in
requirements.txt. docs/TOOLCHAINS.md has the figures these tests print (`-s`).

- Each FMU alone, in each importer, against the model core's own output (examples/core_csv.rs).
- `fmpy simulate` on the command line with no simulation options samples at 12 kHz.
- bearing_rotor.ssp, loaded unchanged by libcosim and Ecos: stable, the journal at the bearing's
  own equilibrium in the static case, the BPFI line in the disk acceleration, and the results of
  the project's runner (system_runner.py) within what the communication step explains.

Adding an FMU to every check is one entry in FMUS.
"""

import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import importers
import system_runner
from conftest import (FMU_DIR, INPUTS, OUTPUTS, ROOT, STATIC_AT_REST, STATIC_RECORD, assert_settled_at_the_bearings_equilibrium,
                      envelope_spectrum, relative_difference, with_ssd)


# Every packaged FMU of the bearing (built by `cargo run -p bearing-packaging`).
FMUS = {
    "bearing.fmu": FMU_DIR / "bearing.fmu",
    "bearing-fmi3.fmu": FMU_DIR / "bearing-fmi3.fmu",
}


@pytest.fixture(params=list(FMUS))
def fmu(request):
    path = FMUS[request.param]
    if not path.is_file():
        pytest.fail(f"{path} not found: build it with `cargo run -p bearing-packaging` (scripts/test.sh does)")
    return str(path)


def core_at(rate, case, directory):
    """The model core's result for a case of MODEL.md section 9 sampled at `rate` Hz."""
    out = pathlib.Path(directory) / f"core_case{case}_{rate}.csv"
    if not out.exists():
        subprocess.run(["cargo", "run", "-q", "--example", "core_csv", "--", str(case), str(out), str(rate)],
                       cwd=ROOT, check=True)
    return np.genfromtxt(out, delimiter=",", names=True, dtype=None)


@pytest.fixture(scope="module")
def core_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("core_rates")


# --- each FMU alone --------------------------------------------------------------------------------

# libcosim counts time in whole nanoseconds, so it cannot step 1/12000 s: 10 kHz is the rate all
# three importers can run.
ALONE = [("fmpy", 12000), ("ecos", 12000), ("fmpy", 10000), ("libcosim", 10000), ("ecos", 10000)]


# The FMI versions each pinned importer runs. libcosim 0.11.2 (libcosimpy 0.0.6) refuses an FMI 3.0
# FMU ("Unsupported FMI version"); the test pins that, so a libcosimpy that runs it is noticed.
RUNS_FMI = {"fmpy": {"2.0", "3.0"}, "libcosim": {"2.0"}, "ecos": {"2.0", "3.0"}}


def input_table(core):
    """The core's inputs at every communication point, as the importers take them."""
    table = np.zeros(len(core), dtype=[("time", np.float64)] + [(name, np.float64) for name in INPUTS])
    for name in ["time"] + INPUTS:
        table[name] = core[name]
    return table


@pytest.mark.parametrize("case", [1, 5], ids=["case1", "case5-run-up"])
@pytest.mark.parametrize("importer,rate", ALONE, ids=[f"{i}-{r}Hz" for i, r in ALONE])
def test_the_fmu_alone_gives_the_model_cores_output_in_each_importer(fmu, importer, rate, case, core_dir):
    """Case 1: the CWRU defaults; case 5: a run-up, speed and defect width set by the importer at
    every communication point (docs/MODEL.md section 9)."""
    core = core_at(rate, case, core_dir)
    reference = core[1:]
    n = len(reference)
    run = importers.FMU_IMPORTERS[importer]
    version = read_model_description(fmu, validate=False).fmiVersion
    if version not in RUNS_FMI[importer]:
        with pytest.raises(importers.LibcosimError, match="Unsupported FMI version"):
            run(fmu, 1.0 / rate, n, OUTPUTS)
        print(f"\n{pathlib.Path(fmu).name} (FMI {version}) in {importer}: refused, as pinned")
        return
    result = run(fmu, 1.0 / rate, n, OUTPUTS, inputs=input_table(core))
    assert np.allclose(result["time"], reference["time"], rtol=0, atol=1e-12)
    worst = {name: relative_difference(result[name], reference[name]) for name in OUTPUTS}
    name = max(worst, key=worst.get)
    print(f"\n{pathlib.Path(fmu).name} in {importer} at {rate} Hz, case {case} ({n / rate:g} s): largest "
          f"difference to the core {worst[name]:.3g} of max |{name}| (x-acceleration: {worst['ax']:.3g})")
    if case == 5:
        assert result["bpfi"][-1] > 5 * result["bpfi"][0], "the run-up reached the FMU"
    assert worst[name] <= 1e-9, (name, worst[name])
    assert np.max(np.abs(result["ax"])) > 10.0, "the impacts are there"


def test_libcosim_refuses_a_step_that_is_not_whole_nanoseconds(fmu):
    with pytest.raises(ValueError, match=r"whole nanoseconds: step 8\.33.*e-05 s is 83333\.3"):
        importers.fmu_libcosim(fmu, 1.0 / 12000.0, 10, ["x"])


def test_fmpy_validates_the_fmu(fmu):
    assert validate_fmu(fmu) == []


def test_plain_fmpy_simulate_on_the_command_line_samples_at_12_khz(fmu, tmp_path):
    """The command users name, with no simulation options (only where to write the result):
    the default experiment (0.08 s, 1/12000 s) is short enough that fmpy keeps its step."""
    csv = tmp_path / "plain.csv"
    fmpy = pathlib.Path(sys.executable).with_name("fmpy")
    subprocess.run([str(fmpy), "simulate", fmu, "--output-file", str(csv)], check=True,
                   capture_output=True, timeout=300)
    result = np.genfromtxt(csv, delimiter=",", names=True, dtype=None)
    t = result["time"]
    print(f"\nplain `fmpy simulate {pathlib.Path(fmu).name}`: {len(t)} rows, t = {t[0]} .. {t[-1]} s, "
          f"interval {np.diff(t).min():.6g} .. {np.diff(t).max():.6g} s")
    assert len(t) == 961 and t[0] == 0.0 and abs(t[-1] - 0.08) < 1e-12
    assert np.allclose(np.diff(t), 1.0 / 12000.0, rtol=1e-9, atol=0)
    assert np.max(np.abs(result["ax"])) > 10.0, "12 kHz resolves the impacts"


# --- bearing_rotor.ssp -------------------------------------------------------------------------------


SSP_IMPORTERS = list(importers.SSP_IMPORTERS)
COMPARED = ["bearing.x", "bearing.y", "bearing.ax", "rotor.disk_x", "rotor.disk_ax",
            "rotor.journal_force_x", "rotor.journal_force_y"]
# Both engines read outputs right after fmi2DoStep and set them as inputs for the next step: the
# rotor's force on the journal (a direct feedthrough of the journal position) is one step older
# than in the runner. With that delay the loop is unstable at 1/12,000 s (the journal leaves the
# bearing) and stable from 1/48,000 s; 1/50,000 s is the coarsest such step both can count.
SSP_STEP = 2e-5  # s
EQUILIBRIUM_X = 2.9021e-5  # m, the bearing's static equilibrium under 300 N (MODEL.md section 6)


def test_both_engines_load_the_ssp_with_its_bindings(system):
    for importer in SSP_IMPORTERS:
        r = importers.SSP_IMPORTERS[importer](system, SSP_STEP, 2, ["bearing.shaft_speed", "rotor.shaft_speed",
                                                                   "bearing.defect_width", "bearing.x"])
        assert np.all(r["bearing.shaft_speed"] == 188.1813999500286), importer
        assert np.all(r["rotor.shaft_speed"] == 188.1813999500286), importer
        assert np.all(r["bearing.defect_width"] == 0.1778e-3), importer
        assert abs(r["bearing.x"][0] - EQUILIBRIUM_X) < 1e-7, (importer, r["bearing.x"][0])


@pytest.mark.parametrize("importer,message", [("libcosim", r"No such node \(<xmlattr>\.startElement\)"),
                                              ("ecos", r"No element named: $")])
def test_both_engines_refuse_a_connection_from_a_system_connector(importer, message, system, tmp_path):
    """Valid SSP 1.0 (the runner loads it), refused by both engines: why the .ssp binds the shaft
    speed on each component instead of connecting a system parameter to both."""
    edited = with_ssd(system.ssp_path, tmp_path, lambda s: s.replace(
        "    <ssd:Elements>",
        '    <ssd:Connectors>\n'
        '      <ssd:Connector name="shaft_speed" kind="parameter"><ssc:Real unit="rad/s"/></ssd:Connector>\n'
        "    </ssd:Connectors>\n    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n"
        '      <ssv:ParameterSet version="1.0" name="system"><ssv:Parameters>\n'
        '        <ssv:Parameter name="shaft_speed"><ssv:Real value="188.1813999500286" unit="rad/s"/></ssv:Parameter>\n'
        "      </ssv:Parameters></ssv:ParameterSet>\n"
        "    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n    <ssd:Elements>", 1
    ).replace("    </ssd:Connections>",
              '      <ssd:Connection startConnector="shaft_speed" endElement="rotor" endConnector="shaft_speed"/>\n'
              "    </ssd:Connections>"))
    system_runner.load_system(edited)
    assert importers.ssp_load_error(importer, system.ssp_path) is None
    error = importers.ssp_load_error(importer, edited)
    print(f"\n{importer} on a connection from a system connector: {error!r}")
    assert error is not None and re.search(message, error), error


@pytest.fixture(scope="module")
def runner_runs(system):
    """The runner at SSP_STEP and at half of it, 0.2 s."""
    return {h: system_runner.simulate(system, h, stop_time=0.2, record=COMPARED)[1:]
            for h in (SSP_STEP, SSP_STEP / 2)}


@pytest.fixture(scope="module")
def engine_runs(system):
    return {(importer, h): importers.SSP_IMPORTERS[importer](system, h, int(round(0.2 / h)), COMPARED)
            for importer in SSP_IMPORTERS for h in (SSP_STEP, SSP_STEP / 2)}


@pytest.mark.parametrize("importer", SSP_IMPORTERS)
def test_the_ssp_runs_stable_and_as_the_runner_within_what_the_step_explains(importer, runner_runs, engine_runs):
    h = SSP_STEP / 2
    reference = runner_runs[h]
    runner_coarse = runner_runs[SSP_STEP]
    fine, coarse = engine_runs[importer, h], engine_runs[importer, SSP_STEP]
    assert np.allclose(fine["time"], reference["time"], rtol=0, atol=1e-12)
    assert all(np.all(np.isfinite(fine[name])) for name in COMPARED)
    # Stable: the journal stays within a few contact deflections of its equilibrium.
    assert np.max(np.abs(fine["bearing.x"] - EQUILIBRIUM_X)) < 5e-6
    assert np.max(np.abs(coarse["bearing.y"])) < 5e-6
    print(f"\n{importer} vs the runner, 0.2 s, max |difference| / max |runner| at the common instants:")
    for name in COMPARED:
        at_h = relative_difference(fine[name], reference[name])
        at_2h = relative_difference(coarse[name], reference[name][1::2])
        # What one step explains: how much the runner's own result moves when its step doubles.
        step_effect = relative_difference(runner_coarse[name], reference[name][1::2])
        print(f"  {name:24s} at {h:.0e} s: {at_h:.2e}   at {2 * h:.0e} s: {at_2h:.2e}   "
              f"(runner {2 * h:.0e} vs {h:.0e} s: {step_effect:.2e})")
        # One step more delay in the loop: the same order as the runner's own first-order error.
        assert at_h < 2.0 * step_effect, (name, at_h, step_effect)
    # In the load direction the difference shrinks with the step: it is the step's.
    for name in ("bearing.x", "bearing.ax", "rotor.disk_ax", "rotor.journal_force_x"):
        assert relative_difference(fine[name], reference[name]) < 0.6 * relative_difference(
            coarse[name], reference[name][1::2]), name
    assert relative_difference(fine["bearing.x"], reference["bearing.x"]) < 3e-3


def test_libcosim_and_ecos_move_the_system_identically(engine_runs):
    """Same scheme (Jacobi, outputs read after each step): the displacements agree to the bit.
    Ecos records the outputs again after setting the inputs, libcosim right after the step, so
    the direct-feedthrough outputs (the shaft force, the accelerations) differ by that update."""
    h = SSP_STEP / 2
    a, b = engine_runs["libcosim", h], engine_runs["ecos", h]
    for name in ("bearing.x", "bearing.y", "rotor.disk_x"):
        assert np.array_equal(a[name], b[name]), name
    for name in ("bearing.ax", "rotor.disk_ax", "rotor.journal_force_x"):
        d = relative_difference(a[name], b[name])
        print(f"\nlibcosim vs Ecos {name}: {d:.2e}")
        assert 0.0 < d < 0.05, (name, d)


@pytest.mark.parametrize("importer", SSP_IMPORTERS)
def test_static_journal_settles_at_the_bearings_own_equilibrium_in_each_engine(importer, system):
    # 1 s, where the runner needs 0.5 s: the loop's extra step of delay damps the journal's
    # approach less (at 0.5 s it is still 1.3e-4 of y away, at 1 s 3e-7).
    r = importers.SSP_IMPORTERS[importer](system, SSP_STEP, int(round(1.0 / SSP_STEP)), STATIC_RECORD,
                                          parameters=STATIC_AT_REST)
    # The journal at the bearing's equilibrium; through the engine's connection the shaft hands it the static load.
    x_eq = assert_settled_at_the_bearings_equilibrium(r, str(FMU_DIR / "bearing.fmu"), f"{importer}, static, 0 rpm, 1 s")
    # It got there from far away: the ring started at the centre, 25 um from it.
    assert r["bearing.x"][0] < 0.1 * x_eq


@pytest.mark.parametrize("importer", SSP_IMPORTERS)
def test_envelope_of_the_disk_acceleration_shows_the_bpfi_line_in_each_engine(importer, system):
    fs = 1.0 / SSP_STEP
    n = int(round(1.2 * fs))
    record = ["rotor.disk_ax", "bearing.bpfi"]
    defect = importers.SSP_IMPORTERS[importer](system, SSP_STEP, n, record)
    healthy = importers.SSP_IMPORTERS[importer](system, SSP_STEP, n, record, parameters={"bearing.defect_width": 0.0})
    bpfi = defect["bearing.bpfi"][-1]
    assert abs(bpfi - 162.78) < 0.01  # MODEL.md section 2
    band = (1000.0, 2500.0)  # around the coupled contact resonance (1.37 kHz), as for the runner
    one_second = int(round(fs))
    f, e = envelope_spectrum(defect["rotor.disk_ax"][defect["time"] > 0.2][:one_second], fs, band)
    _, e_healthy = envelope_spectrum(healthy["rotor.disk_ax"][healthy["time"] > 0.2][:one_second], fs, band)
    line = int(np.argmin(np.abs(f - bpfi)))
    median = np.median(e[(f > 20.0) & (f < 400.0)])
    print(f"\n{importer}: envelope of disk_ax at {fs:.0f} Hz: line at {f[line]:.1f} Hz (BPFI {bpfi:.2f} Hz), "
          f"{e[line]:.3e} m/s2, {e[line] / median:.1f} x the 20-400 Hz median; healthy {e_healthy[line]:.2e} m/s2")
    assert e[line] == e[line - 5: line + 6].max(), "no local maximum at BPFI"
    assert e[line] > 5.0 * median
    assert e[line] > 100.0 * e_healthy[line]
