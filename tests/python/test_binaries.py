"""The packaged FMU binaries load on the manylinux2014 baseline (glibc 2.17, x86_64) and export
what FMI 2.0 defines.

The packaging command links the Linux binaries against glibc 2.17 (`cargo zigbuild --target
x86_64-unknown-linux-gnu.2.17`), so they load on RHEL 7 and every later glibc, not only on the
build machine's. This reads, with binutils' `objdump -T`, the GLIBC_x.y version of every dynamic
symbol of every binary in target/fmu/*.fmu and in the .ssp's resources.
"""

import pathlib
import re
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description

from conftest import FMU_DIR

GLIBC_BASELINE = (2, 17)  # manylinux2014

# The 34 functions of the FMI 2.0 Co-Simulation API (fmi2Functions.h): 25 common, 9 for CS.
FMI2_CS_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep",
    "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
}


def dynamic_symbols(binary):
    """(name, GLIBC version or None, defined) of every dynamic symbol, from `objdump -T`."""
    objdump = shutil.which("objdump")
    if objdump is None:
        pytest.fail("objdump (binutils) is needed to read the binaries' symbol versions")
    out = subprocess.run([objdump, "-T", str(binary)], check=True, capture_output=True, text=True).stdout
    symbols = []
    for line in out.splitlines():
        # 0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.14) memcpy
        # 0000000000012340 g    DF .text  00000000000000a5  Base        fmi2DoStep
        m = re.match(r"^[0-9a-f]{16} (.{7}) (\S+)\s+[0-9a-f]{16}\s+(\S+)\s+(\S+)$", line)
        if m is None:
            continue
        _, section, version, name = m.groups()
        glibc = re.fullmatch(r"\(?GLIBC_([0-9.]+)\)?", version)
        symbols.append((name, tuple(int(p) for p in glibc.group(1).split(".")) if glibc else None,
                        section != "*UND*"))
    return symbols


def packaged_fmus(tmp_path):
    """Every packaged FMU as (label, path): target/fmu/*.fmu and the FMUs inside target/fmu/*.ssp."""
    fmus = [(f.name, f) for f in sorted(FMU_DIR.glob("*.fmu"))]
    for ssp in sorted(FMU_DIR.glob("*.ssp")):
        with zipfile.ZipFile(ssp) as z:
            for name in z.namelist():
                if name.endswith(".fmu"):
                    fmus.append((f"{ssp.name}:{name}", pathlib.Path(z.extract(name, tmp_path / ssp.stem))))
    return fmus


def test_every_packaged_binary_needs_at_most_glibc_2_17_and_exports_the_fmi2_functions(tmp_path):
    fmus = packaged_fmus(tmp_path)
    labels = {label for label, _ in fmus}
    assert {"bearing.fmu", "rotor.fmu"} <= labels, f"build them first (scripts/test.sh does): {labels}"
    print()
    for label, fmu in fmus:
        md = read_model_description(str(fmu), validate=False)
        with zipfile.ZipFile(fmu) as z:
            binaries = [n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")]
            assert binaries, f"{fmu}: no binary"
            for inner in binaries:
                binary = pathlib.Path(z.extract(inner, tmp_path / label.replace(":", "_")))
                symbols = dynamic_symbols(binary)
                needed = [(v, name) for name, v, defined in symbols if v is not None and not defined]
                exported = {name for name, v, defined in symbols if defined and name.startswith("fmi2")}
                highest, by = max(needed)
                print(f"{label}: {inner}: highest GLIBC_{'.'.join(map(str, highest))} ({by}), "
                      f"{len(exported)} fmi2 exports")
                assert highest <= GLIBC_BASELINE, (
                    f"{label}: {inner} needs GLIBC_{'.'.join(map(str, highest))} ({by}), "
                    f"above the manylinux2014 baseline 2.17")
                if md.fmiVersion == "2.0":
                    assert exported == FMI2_CS_FUNCTIONS, (label, exported ^ FMI2_CS_FUNCTIONS)


def test_the_symbol_reader_sees_the_build_machines_glibc_in_a_system_library():
    """The check above can fail: a library built on this machine (Debian 12, glibc 2.36) needs
    symbols of glibc 2.34 and later."""
    system_library = pathlib.Path("/lib/x86_64-linux-gnu/libstdc++.so.6")
    if not system_library.exists():
        pytest.skip("no Debian x86_64 libstdc++ to read")
    needed = [v for _, v, defined in dynamic_symbols(system_library) if v is not None and not defined]
    assert max(needed) >= (2, 34), max(needed)
