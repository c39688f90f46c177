"""Fixtures for the fmpy tests of bearing.fmu.

The FMU is target/fmu/bearing.fmu (override with BEARING_FMU), built by
`cargo run -p bearing-packaging`; scripts/test.sh builds it before running these tests. The
model core's own results come from `cargo run --example core_csv`.
"""

import ctypes
import os
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy import calloc, free

import system_runner

ROOT = pathlib.Path(__file__).resolve().parents[2]
# Where `cargo run -p bearing-packaging` writes the FMUs and the .ssp.
FMU_DIR = ROOT / "target" / "fmu"
DT = 1.0 / 12000.0

# MODEL.md section 12, in the order of modelDescription.xml.
OUTPUTS = [
    "x", "y", "vx", "vy", "ax", "ay", "contact_force_x", "contact_force_y", "contact_force",
    "max_ball_load", "loaded_balls", "defect_excitation", "shaft_angle", "cage_angle",
    "bpfi", "bpfo", "ftf", "bsf",
]
INPUTS = ["load_x", "load_y", "shaft_speed", "defect_width"]


def built(variable, name, command="cargo run -p bearing-packaging"):
    """target/fmu/<name>, or the file the environment variable names; fails the test with the
    command that builds it when it is missing."""
    path = pathlib.Path(os.environ.get(variable, FMU_DIR / name))
    if not path.is_file():
        pytest.fail(f"{path} not found: build it with `{command}` (scripts/test.sh does)")
    return str(path)


@pytest.fixture(scope="session")
def fmu_path():
    return built("BEARING_FMU", "bearing.fmu")


def description_of(path_fixture):
    """A session fixture: the model description of the FMU that the fixture `path_fixture` gives."""
    @pytest.fixture(scope="session")
    def description(request):
        return read_model_description(request.getfixturevalue(path_fixture))
    return description


model_description = description_of("fmu_path")


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory):
    directory = tmp_path_factory.mktemp("bearing_fmu")
    with zipfile.ZipFile(fmu_path) as z:
        z.extractall(directory)
    return str(directory)


@pytest.fixture(scope="session")
def vrs(model_description):
    return {v.name: v.valueReference for v in model_description.modelVariables}


def core_result(case, directory):
    """The model core's result for a case of MODEL.md section 9, as a structured array."""
    out = pathlib.Path(directory) / f"core_case{case}.csv"
    if not out.exists():
        subprocess.run(
            ["cargo", "run", "-q", "--example", "core_csv", "--", str(case), str(out)],
            cwd=ROOT, check=True,
        )
    return np.genfromtxt(out, delimiter=",", names=True, dtype=None)


@pytest.fixture(scope="session")
def core(tmp_path_factory):
    directory = tmp_path_factory.mktemp("core")
    cache = {}

    def get(case):
        if case not in cache:
            cache[case] = core_result(case, directory)
        return cache[case]

    return get


# fmpy's logger proxy keeps one target logger for the whole process, the one of its last
# addLoggerProxy call, and fmpy's default callbacks use the proxy too: a Host's logger must outlive
# the Host, or an FMU that fmpy instantiated with its defaults and that logs later (a refused call
# inside simulate_ssp) calls freed memory.
_PROXIED_LOGGERS = []


class Host:
    """Callbacks whose logger records (status, category, message); keeps the ctypes objects alive."""

    def __init__(self, raw=False):
        self.messages = []

        def logger(env, instance, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self._logger = fmi2CallbackLoggerTYPE(logger)
        _PROXIED_LOGGERS.append(self._logger)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        if not raw:
            # fmpy's C proxy formats the printf-style message before calling Python.
            from fmpy.logging import addLoggerProxy
            addLoggerProxy(ctypes.byref(self.callbacks))

    def errors(self):
        return [m for s, _, m in self.messages if s == 3]


@pytest.fixture
def make_slave(model_description, unzipped):
    """Creates instantiated FMU2Slave objects with their Host; frees them after the test."""
    made = []

    def make(name="instance", guid=None, logging_on=True, directory=None, raw_logger=False):
        host = Host(raw=raw_logger)
        slave = FMU2Slave(
            guid=guid or model_description.guid,
            unzipDirectory=directory or unzipped,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        slave.instantiate(callbacks=host.callbacks, loggingOn=logging_on)
        made.append(slave)
        return slave, host

    yield make
    for slave in made:
        slave.freeInstance()


def initialize(slave, tolerance=1e-6, start=0.0, stop=None):
    slave.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def saved_after(make_slave, vrs, steps):
    """A new initialized slave after `steps` steps, its Host, and an FMU state saved there."""
    slave, host = make_slave()
    initialize(slave)
    run(slave, vrs, 0, steps)
    return slave, host, slave.getFMUstate()


def run(slave, vrs, k0, n, names=("x", "ax", "shaft_angle")):
    """n communication steps of DT from k0*DT; the named outputs after each."""
    refs = [vrs[name] for name in names]
    out = []
    for k in range(k0, k0 + n):
        t = k * DT
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=(k + 1) * DT - t)
        out.append(slave.getReal(refs))
    return out


# --- the bearing with the rotor (test_system.py with the project's runner, test_importers.py in
# libcosim and Ecos) ---------------------------------------------------------------------------------


def relative_difference(a, b):
    """max |a - b| / max |b|."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def envelope_spectrum(signal, fs, band):
    """Amplitude spectrum of the Hilbert envelope of `signal` band-passed to `band` (Hz)."""
    x = signal - signal.mean()
    n = len(x)
    spectrum = np.fft.fft(x)
    f = np.fft.fftfreq(n, 1.0 / fs)
    spectrum[(np.abs(f) < band[0]) | (np.abs(f) > band[1])] = 0.0
    analytic = np.zeros(n)
    analytic[0] = 1.0
    analytic[1:(n + 1) // 2] = 2.0
    if n % 2 == 0:
        analytic[n // 2] = 1.0
    envelope = np.abs(np.fft.ifft(spectrum * analytic))
    envelope -= envelope.mean()
    window = np.hanning(n)
    return np.fft.rfftfreq(n, 1.0 / fs), np.abs(np.fft.rfft(envelope * window)) * 2.0 / window.sum()


def with_ssd(ssp_path, tmp_path, edit):
    """A copy of the .ssp whose SystemStructure.ssd is edit(text)."""
    out = tmp_path / "edited.ssp"
    with zipfile.ZipFile(ssp_path) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "SystemStructure.ssd":
                edited = edit(data.decode())
                assert edited != data.decode(), "the edit changed nothing"
                data = edited.encode()
            dst.writestr(item, data)
    return str(out)


def bearing_equilibrium(bearing_fmu, load_x, load_y):
    """The bearing's own static equilibrium under (load_x, load_y), healthy: its start state with
    start_at_equilibrium (bearing::model's Newton solution, MODEL.md section 6)."""
    r = simulate_fmu(bearing_fmu, stop_time=DT, output_interval=DT, output=["x", "y"],
                     start_values={"load_x": load_x, "load_y": load_y, "defect_width": 0.0})
    return r["x"][0], r["y"][0]


STATIC = {"rotor.unbalance_mass": 0.0, "bearing.defect_width": 0.0, "rotor.static_load_y": -150.0,
          # both start away from equilibrium: the ring at the centre, the disk on the journal
          "bearing.start_at_equilibrium": False, "rotor.start_at_equilibrium": False}


@pytest.fixture(scope="session")
def ssp_path():
    return built("BEARING_ROTOR_SSP", "bearing_rotor.ssp", "cargo run -p bearing-packaging -- system")


@pytest.fixture(scope="session")
def system(ssp_path):
    """bearing_rotor.ssp read and checked by the example's runner."""
    return system_runner.load_system(ssp_path)


# At rest: the static load alone.
STATIC_AT_REST = {**STATIC, "bearing.shaft_speed": 0.0, "rotor.shaft_speed": 0.0}
# What a static run records.
STATIC_RECORD = ["bearing.x", "bearing.y", "rotor.journal_force_x", "rotor.journal_force_y"]


def assert_settled_at_the_bearings_equilibrium(r, bearing_fmu, what):
    """The end of a STATIC_AT_REST run (recorded: STATIC_RECORD): the journal at the bearing's own
    equilibrium under the rotor's static load, which the shaft hands it. Returns the equilibrium's x."""
    x_eq, y_eq = bearing_equilibrium(bearing_fmu, 300.0, -150.0)
    end = r[-1]
    print(f"\n{what}: journal ({end['bearing.x']:.6e}, {end['bearing.y']:.6e}) m, "
          f"bearing equilibrium ({x_eq:.6e}, {y_eq:.6e}) m")
    assert abs(end["bearing.x"] - x_eq) < 1e-4 * abs(x_eq)
    assert abs(end["bearing.y"] - y_eq) < 1e-4 * abs(y_eq)
    assert abs(end["rotor.journal_force_x"] - 300.0) < 1e-2
    assert abs(end["rotor.journal_force_y"] + 150.0) < 1e-2
    return x_eq
