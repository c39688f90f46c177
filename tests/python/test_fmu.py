"""bearing.fmu driven by fmpy, as users run it: validation, the five cases of MODEL.md section 9
against the model core's own results, FMU states, instances, refusals and recovery, logging."""

import math
import os
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Terminated
from fmpy.validation import validate_fmu

from conftest import DT, INPUTS, OUTPUTS, initialize, run, saved_after

# MODEL.md section 13's outputs, after those of section 12 in modelDescription.xml.
REALISM_OUTPUTS = ["housing_x", "housing_y", "sensor_acceleration"]

# fmi2SetReal of this value panics inside an FMU built with the `panic-test` feature.
PANIC_TEST_VALUE = -1.23456789e-300


def relative_difference(a, b):
    """max |a - b| / max |b| (0 for an all-zero reference equal to a)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = np.max(np.abs(b))
    worst = np.max(np.abs(a - b))
    return worst / scale if scale > 0 else worst


def test_validate_fmu_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_the_fmu_holds_the_binary_the_description_and_the_documentation(fmu_path, model_description):
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
        html = z.read("documentation/index.html").decode()
    assert names == {"modelDescription.xml", "binaries/linux64/bearing.so", "documentation/index.html"}
    for v in model_description.modelVariables:
        assert f"<code>{v.name}</code>" in html
    assert model_description.guid in html
    cs = model_description.coSimulation
    assert cs.modelIdentifier == "bearing"
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    e = model_description.defaultExperiment
    assert tuple(map(float, (e.startTime, e.stopTime, e.stepSize, e.tolerance))) == (0.0, 0.08, 1.0 / 12000.0, 1e-6)


def test_units_and_display_units(model_description):
    units = {u.name: [d.name for d in u.displayUnits] for u in model_description.unitDefinitions}
    assert units["rad/s"] == ["rpm"] and "mm" in units["m"] and "µm" in units["m"]
    by_name = {v.name: v for v in model_description.modelVariables}
    assert by_name["shaft_speed"].displayUnit == "rpm"
    assert by_name["defect_width"].displayUnit == "mm"
    assert by_name["x"].displayUnit == "µm"
    assert all(v.description for v in model_description.modelVariables)
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    assert outputs == OUTPUTS + REALISM_OUTPUTS


def test_default_simulation_matches_the_core_on_case_1(fmu_path, core):
    reference = core(1)
    result = simulate_fmu(fmu_path, stop_time=0.1, output_interval=DT, output=OUTPUTS)
    assert len(result) == len(reference) == 1201
    assert np.array_equal(result["time"], reference["time"])
    worst = max(relative_difference(result[name], reference[name]) for name in OUTPUTS)
    assert worst <= 1e-9, worst
    print(f"case 1 through fmpy: worst relative difference to the core {worst:.3g}")


def input_table(reference):
    """An fmpy input table holding the core's inputs at every communication point."""
    dtype = [("time", np.float64)] + [(name, np.float64) for name in INPUTS]
    table = np.zeros(len(reference), dtype=dtype)
    for name in ["time"] + INPUTS:
        table[name] = reference[name]
    return table


START_VALUES = {
    1: {},
    2: {"start_at_equilibrium": False},
    3: {"paper_defect_angle": True},
    4: {},
    5: {},
}


@pytest.mark.parametrize("case", [1, 2, 3, 4, 5])
def test_every_case_runs_through_fmpy_and_matches_the_core(fmu_path, core, case):
    reference = core(case)
    duration = float(reference["time"][-1])
    result = simulate_fmu(
        fmu_path,
        stop_time=duration,
        output_interval=DT,
        start_values=START_VALUES[case],
        input=input_table(reference),
        output=OUTPUTS + INPUTS,
    )
    assert len(result) == len(reference)
    for name in INPUTS:
        # Recorded after each step, before fmpy applies the next input: the one held over the step.
        assert np.array_equal(result[name][1:], reference[name][:-1]), name
    worst = max(relative_difference(result[name], reference[name]) for name in OUTPUTS)
    assert worst <= 1e-9, (case, worst)
    if case == 5:
        # The run-up: speed and defect width change along the run.
        assert result["bpfi"][-1] > 5 * result["bpfi"][0]
        assert reference["defect_width"][-1] == 0.5e-3


def test_fmpy_simulate_with_no_options_runs_the_default_experiment(fmu_path):
    result = simulate_fmu(fmu_path)
    assert result["time"][0] == 0.0 and math.isclose(result["time"][-1], 0.08)
    assert np.all(np.isfinite(result["ax"]))


def test_get_and_set_state_roll_back_exactly(make_slave, vrs):
    slave, _, state = saved_after(make_slave, vrs, 60)
    first = run(slave, vrs, 60, 120)
    slave.setFMUstate(state)
    assert run(slave, vrs, 60, 120) == first
    slave.freeFMUstate(state)


def test_serialized_state_round_trips_into_another_instance(make_slave, vrs):
    a, _ = make_slave("a")
    initialize(a)
    a.setReal([vrs["load_x"]], [450.0])
    run(a, vrs, 0, 50)
    state = a.getFMUstate()
    data = a.serializeFMUstate(state)
    assert data[:8] == b"FMI2STAT"
    reference = run(a, vrs, 50, 100)

    b, _ = make_slave("b")
    restored = b.deSerializeFMUstate(data)
    b.setFMUstate(restored)
    assert b.getReal([vrs["load_x"]]) == [450.0]
    assert run(b, vrs, 50, 100) == reference
    assert b.serializeFMUstate(restored) == data
    b.freeFMUstate(restored)
    a.freeFMUstate(state)


def test_corrupted_serialized_states_are_refused(make_slave, vrs):
    slave, host, state = saved_after(make_slave, vrs, 10)
    data = slave.serializeFMUstate(state)
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0x01
    version = bytearray(data)
    version[8] = 2
    for bad, why in [
        (data[: len(data) // 2], "length mismatch"),
        (bytes(flipped), "checksum mismatch"),
        (bytes(version), "format version 2"),
        (b"\x89PNG\r\n\x1a\n" + bytes(40), "not a serialized FMU state"),
    ]:
        with pytest.raises(FMICallException) as e:
            slave.deSerializeFMUstate(bad)
        assert e.value.status == 3
        assert why in host.errors()[-1], host.errors()[-1]
        slave.setFMUstate(state)
    # Empty: fmpy's buffer of size 0.
    with pytest.raises(FMICallException):
        slave.deSerializeFMUstate(b"")
    assert "empty" in host.errors()[-1]
    slave.setFMUstate(state)
    slave.freeFMUstate(state)


def test_two_instances_are_independent(make_slave, vrs):
    a, _ = make_slave("a")
    b, _ = make_slave("b")
    initialize(a)
    initialize(b)
    b.setReal([vrs["shaft_speed"]], [-300.0])
    ra = run(a, vrs, 0, 100)
    rb = run(b, vrs, 0, 100)
    assert ra != rb
    c, _ = make_slave("c")
    initialize(c)
    assert run(c, vrs, 0, 100) == ra, "a third instance repeats the first"


def test_a_wrong_guid_gives_no_instance(make_slave):
    with pytest.raises(Exception, match="Failed to instantiate"):
        make_slave(guid="{00000000-0000-0000-0000-000000000000}")


def refusals(vrs):
    """Calls that must be refused: (what, function that provokes it, expected log text)."""
    return [
        ("wrong state", lambda s: s.setReal([vrs["damping"]], [100.0]),
         "fmi2SetReal: damping (vr 20) cannot be set in state stepComplete"),
        ("output set", lambda s: s.setReal([vrs["ax"]], [0.0]), "ax (vr 104) cannot be set"),
        ("unknown value reference", lambda s: s.getReal([9999]),
         "fmi2GetReal: unknown value reference 9999: no Real variable has it"),
        ("non-finite input", lambda s: s.setReal([vrs["load_x"]], [float("nan")]),
         "fmi2SetReal: load_x (vr 1) = NaN is not a finite number"),
        ("infinite input", lambda s: s.setReal([vrs["shaft_speed"]], [float("inf")]),
         "shaft_speed (vr 3) = inf is not a finite number"),
        ("defect width >= ball diameter", lambda s: s.setReal([vrs["defect_width"]], [9e-3]),
         "fmi2SetReal: defect_width = 0.009 is out of range: must be in [0, ball_diameter = 0.008)"),
        ("negative defect width", lambda s: s.setReal([vrs["defect_width"]], [-1e-3]),
         "defect_width (vr 4) = -0.001 is outside its range [0, +inf)"),
        ("step off the communication point", lambda s: s.doStep(currentCommunicationPoint=0.5, communicationStepSize=DT),
         "fmi2DoStep: currentCommunicationPoint = 0.5 does not match"),
        ("zero step", lambda s: s.doStep(currentCommunicationPoint=20 * DT, communicationStepSize=0.0),
         "communicationStepSize = 0"),
    ]


@pytest.mark.parametrize("index", range(9))
@pytest.mark.parametrize("recovery", ["setFMUstate", "reset"])
def test_refused_calls_log_a_message_and_the_instance_recovers(make_slave, vrs, index, recovery):
    what, provoke, expected = refusals(vrs)[index]
    slave, host, state = saved_after(make_slave, vrs, 20)
    reference = run(slave, vrs, 20, 30)
    slave.setFMUstate(state)
    before = slave.getReal([vrs["x"], vrs["load_x"], vrs["defect_width"]])
    with pytest.raises(FMICallException) as e:
        provoke(slave)
    assert e.value.status == 3, what
    assert any(expected in m for m in host.errors()), (what, host.errors())
    assert slave.getReal([vrs["x"], vrs["load_x"], vrs["defect_width"]]) == before, "nothing changed"
    with pytest.raises(FMICallException):
        slave.doStep(currentCommunicationPoint=20 * DT, communicationStepSize=DT)  # error state
    if recovery == "setFMUstate":
        slave.setFMUstate(state)
        assert run(slave, vrs, 20, 30) == reference
    else:
        slave.reset()
        initialize(slave)
        assert run(slave, vrs, 0, 20)  # usable again from the start
    slave.freeFMUstate(state)


def test_the_logger_gets_the_format_percent_s_and_the_text_as_argument(make_slave, vrs):
    # Without fmpy's formatting proxy the callback sees the raw format argument.
    slave, host = make_slave(raw_logger=True)
    initialize(slave)
    with pytest.raises(FMICallException):
        slave.getReal([12345])
    assert host.messages, "something was logged"
    assert all(message == "%s" for _, _, message in host.messages)
    categories = {c for _, c, _ in host.messages}
    assert categories <= {"logEvents", "logCalls", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal"}
    assert "logStatusError" in categories


def test_debug_logging_follows_set_debug_logging(make_slave, vrs):
    slave, host = make_slave(logging_on=False)
    initialize(slave)
    run(slave, vrs, 0, 5)
    assert host.messages == []
    slave.setDebugLogging(True, ["logCalls"])
    run(slave, vrs, 5, 1)
    assert [c for _, c, _ in host.messages] == ["logCalls"]
    assert host.messages[0][2].startswith("fmi2DoStep(currentCommunicationPoint=")


def test_status_after_a_normal_step(make_slave, vrs):
    slave, _ = make_slave()
    initialize(slave)
    run(slave, vrs, 0, 3)
    assert slave.getRealStatus(fmi2LastSuccessfulTime) == 3 * DT
    assert slave.getBooleanStatus(fmi2Terminated) is False or slave.getBooleanStatus(fmi2Terminated) == 0


@pytest.mark.skipif("BEARING_PANIC_TEST_LIB" not in os.environ,
                    reason="needs a bearing library built with --features panic-test (scripts/test.sh builds one)")
def test_a_panic_inside_the_fmu_is_an_error_and_python_survives(make_slave, unzipped, tmp_path, vrs):
    directory = tmp_path / "panic_fmu"
    shutil.copytree(unzipped, directory)
    shutil.copy(os.environ["BEARING_PANIC_TEST_LIB"], directory / "binaries" / "linux64" / "bearing.so")
    slave, host = make_slave(directory=str(directory))
    initialize(slave)
    with pytest.raises(FMICallException) as e:
        slave.setReal([vrs["load_y"]], [PANIC_TEST_VALUE])
    assert e.value.status == 3
    assert any("internal error (panic): panic-test: load_y" in m for m in host.errors()), host.errors()
    slave.reset()
    initialize(slave)
    assert len(run(slave, vrs, 0, 10)) == 10


def test_the_same_run_in_two_processes_is_bit_identical(fmu_path, tmp_path):
    import subprocess
    import sys

    code = (
        "import sys; from fmpy import simulate_fmu; "
        "r = simulate_fmu(sys.argv[1], stop_time=0.05, output_interval=1/12000, "
        "output=['x', 'y', 'ax', 'contact_force', 'loaded_balls']); "
        "open(sys.argv[2], 'wb').write(r.tobytes())"
    )
    for i in range(2):
        subprocess.run([sys.executable, "-c", code, fmu_path, str(tmp_path / f"run{i}.bin")], check=True)
    first, second = (tmp_path / "run0.bin").read_bytes(), (tmp_path / "run1.bin").read_bytes()
    assert len(first) >= 601 * 5 * 4, "601 rows of time and 5 outputs"
    assert first == second


def test_realism_options_through_fmpy_are_seeded_and_ring_the_sensor(fmu_path):
    """MODEL.md section 13 set as start values: an outer-race defect in the housing, with slip and
    noise. Equal seeds give identical runs and another seed another run; without slip every ball
    pass (one per 1/BPFO) rings the sensor far above the healthy bearing's level."""
    outer = {"defect_location": 1, "housing": True, "defect_width": 0.5e-3}

    def simulate(**start):
        return simulate_fmu(fmu_path, stop_time=0.1, output_interval=DT, start_values=start,
                            output=["sensor_acceleration", "housing_x", "bpfo"])

    a = simulate(**outer, slip=0.02, sensor_noise=0.1, seed=3)
    b = simulate(**outer, slip=0.02, sensor_noise=0.1, seed=3)
    c = simulate(**outer, slip=0.02, sensor_noise=0.1, seed=4)
    assert np.array_equal(a["sensor_acceleration"], b["sensor_acceleration"])
    assert not np.array_equal(a["sensor_acceleration"], c["sensor_acceleration"])
    assert np.all(np.isfinite(a["sensor_acceleration"])) and np.any(a["housing_x"] != 0.0)

    periodic = simulate(**outer)
    healthy = simulate(housing=True, defect_width=0.0)
    settled = periodic["time"] > 0.02
    background = np.max(np.abs(healthy["sensor_acceleration"][settled]))
    period = 1.0 / periodic["bpfo"][-1]
    windows = np.floor((periodic["time"][settled] - 0.02) / period).astype(int)
    signal = np.abs(periodic["sensor_acceleration"][settled])
    full = [k for k in np.unique(windows) if (k + 1) * period + 0.02 <= 0.1]
    assert len(full) >= 7
    for k in full:
        assert np.max(signal[windows == k]) > 10 * background, (k, background)
