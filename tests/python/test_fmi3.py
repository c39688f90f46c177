"""bearing-fmi3.fmu (FMI 3.0 Co-Simulation) driven by fmpy, as users run it: validation, the
exported functions, the interface (structural parameter, array output, units), simulation, and the
same results bit for bit as bearing.fmu (FMI 2.0) at equal steps."""

import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi3 import FMU3Slave, _FMU3
from fmpy.validation import validate_fmu

from conftest import DT, OUTPUTS, built, description_of

REAL_OUTPUTS = [name for name in OUTPUTS if name != "loaded_balls"]


@pytest.fixture(scope="session")
def fmi3_path():
    return built("BEARING_FMI3_FMU", "bearing-fmi3.fmu")


fmi3_description = description_of("fmi3_path")


def test_validate_fmu_reports_no_problems(fmi3_path):
    assert validate_fmu(fmi3_path) == []


def test_the_fmu_holds_the_binary_the_description_and_the_documentation(fmi3_path, fmi3_description):
    with zipfile.ZipFile(fmi3_path) as z:
        names = set(z.namelist())
    assert names == {"modelDescription.xml", "binaries/x86_64-linux/bearing.so", "documentation/index.html"}
    md = fmi3_description
    assert md.fmiVersion == "3.0"
    cs = md.coSimulation
    assert cs.modelIdentifier == "bearing"
    # fmpy keeps its FMI 2.0 attribute names (canGetAndSetFMUstate) for the FMI 3.0 flags.
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.hasEventMode
    assert md.modelExchange is None and md.scheduledExecution is None


def test_every_fmi3_function_an_importer_binds_is_exported(fmi3_path, tmp_path):
    with zipfile.ZipFile(fmi3_path) as z:
        z.extract("binaries/x86_64-linux/bearing.so", tmp_path)
    library = tmp_path / "binaries" / "x86_64-linux" / "bearing.so"
    symbols = subprocess.run(
        ["nm", "-D", "--defined-only", str(library)], check=True, capture_output=True, text=True
    ).stdout.split()
    exported = {s for s in symbols if s.startswith("fmi3")}
    wanted = {name for name in dir(_FMU3) if name.startswith("fmi3")}
    assert len(wanted) == 75
    assert wanted <= exported, sorted(wanted - exported)
    print(f"{len(exported)} fmi3* functions exported (nm -D), all {len(wanted)} that fmpy binds")


def test_structural_parameter_array_output_and_units(fmi3_description, model_description):
    by_name = {v.name: v for v in fmi3_description.modelVariables}
    time = by_name["time"]
    assert (time.causality, time.valueReference) == ("independent", 0)
    balls = by_name["ball_count"]
    assert (balls.type, balls.causality, balls.variability, balls.start) == ("UInt64", "structuralParameter", "fixed", "9")
    loads = by_name["ball_loads"]
    assert (loads.type, loads.causality, loads.unit) == ("Float64", "output", "N")
    assert loads.dimensions[0].valueReference == balls.valueReference
    assert loads.shape == (9,)
    assert by_name["loaded_balls"].type == "Int32"
    assert by_name["paper_defect_angle"].type == "Boolean"
    units = {u.name: [d.name for d in u.displayUnits] for u in fmi3_description.unitDefinitions}
    assert units["rad/s"] == ["rpm"] and units["m"] == ["mm", "µm"]
    assert by_name["shaft_speed"].displayUnit == "rpm"
    assert by_name["x"].displayUnit == "µm"
    outputs = [v.name for v in fmi3_description.modelVariables if v.causality == "output"]
    fmi2_outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    assert outputs == fmi2_outputs + ["ball_loads"]
    assert fmi2_outputs[: len(OUTPUTS)] == OUTPUTS


def test_simulation_and_bit_identity_with_the_fmi2_fmu(fmi3_path, fmu_path, model_description):
    # Every Real output of bearing.fmu (the paper's and those of docs/MODEL.md section 13).
    real_outputs = [v.name for v in model_description.modelVariables
                    if v.causality == "output" and v.type == "Real"]
    assert set(REAL_OUTPUTS) <= set(real_outputs)
    options = dict(stop_time=0.02, step_size=DT, output_interval=DT, start_values={"load_y": 40.0})
    fmi3 = simulate_fmu(fmi3_path, output=real_outputs + ["loaded_balls", "ball_loads"], **options)
    fmi2 = simulate_fmu(fmu_path, output=real_outputs + ["loaded_balls"], **options)
    assert len(fmi3) == len(fmi2) == 241
    assert np.array_equal(fmi3["time"], fmi2["time"])
    worst = max(float(np.max(np.abs(fmi3[n] - fmi2[n]))) for n in real_outputs)
    for name in real_outputs + ["loaded_balls"]:
        assert np.array_equal(fmi3[name], fmi2[name]), name
    loads = fmi3["ball_loads"]
    assert loads.shape == (241, 9)
    assert np.array_equal(loads.max(axis=1), fmi3["max_ball_load"])
    assert np.array_equal((loads > 0).sum(axis=1), fmi3["loaded_balls"])
    print(f"FMI 3.0 vs FMI 2.0 through fmpy, {len(fmi3)} points x {len(real_outputs)} Real outputs: "
          f"max |difference| {worst}")


def test_configuration_mode_resizes_ball_loads(fmi3_path, fmi3_description, tmp_path):
    by_name = {v.name: v for v in fmi3_description.modelVariables}
    unzipped = tmp_path / "fmu"
    with zipfile.ZipFile(fmi3_path) as z:
        z.extractall(unzipped)
    fmu = FMU3Slave(
        guid=fmi3_description.guid,
        unzipDirectory=str(unzipped),
        modelIdentifier="bearing",
        instanceName="resized",
    )
    fmu.instantiate()
    try:
        fmu.enterConfigurationMode()
        fmu.setUInt64([by_name["ball_count"].valueReference], [12])
        fmu.exitConfigurationMode()
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        for k in range(24):
            fmu.doStep(currentCommunicationPoint=k * DT, communicationStepSize=DT)
        loads = fmu.getFloat64([by_name["ball_loads"].valueReference], nValues=12)
        largest = fmu.getFloat64([by_name["max_ball_load"].valueReference])[0]
        assert len(loads) == 12 and max(loads) == largest > 0
        state = fmu.getFMUState()
        serialized = fmu.serializeFMUState(state)
        fmu.doStep(currentCommunicationPoint=24 * DT, communicationStepSize=DT)
        after = fmu.getFloat64([by_name["x"].valueReference])[0]
        fmu.setFMUState(fmu.deserializeFMUState(serialized))
        fmu.doStep(currentCommunicationPoint=24 * DT, communicationStepSize=DT)
        assert fmu.getFloat64([by_name["x"].valueReference])[0] == after
        fmu.terminate()
    finally:
        fmu.freeInstance()
