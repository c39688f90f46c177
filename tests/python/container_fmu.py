"""The bearing-rotor system as one FMI 2.0 container FMU, with fmpy 0.3.32's container tooling
(fmpy.container_fmu: a prebuilt container binary that loads the two FMUs from its resources/ and
steps them at a fixed internal step).

fmpy builds the container from a Configuration made by hand; with FMI 2.0 components it needed:
- an `independent` variable `time` at value reference 0 (the container binary reserves 0 for
  time, FMI 3 style; without it every container variable reads its neighbour's value);
- connection endpoints whose type is `Float64`: write_configuration copies the components' FMI 2
  type `Real` into the connections, which the binary refuses ("unknown variant `Real`");
- the container's ModelStructure (Outputs, InitialUnknowns) filled in by the caller, or
  validate_fmu reports it.
The container propagates the connections at initialization but, like fmpy's simulate_ssp, reads
outputs right after each internal step, so the rotor's direct-feedthrough force lags the journal
by one more step than with the example's runner.
"""

from __future__ import annotations

import pathlib
import tempfile
import zipfile

import attrs
from fmpy import read_model_description
from fmpy.container_fmu import Configuration
from fmpy.container_fmu.cli import create_container_fmu
from fmpy.container_fmu.config import Component, Connection
from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable, Unknown

import system_runner


def build_container_fmu(system: system_runner.System, internal_step: float, path: str, outputs) -> str:
    """Writes the checked system as a container FMU at `path`; `outputs` are ``element.variable``
    names exposed as ``element_variable``. Parameters: the system parameters and every binding."""
    work = pathlib.Path(tempfile.mkdtemp(prefix="container_"))
    components, variables = {}, {}
    with zipfile.ZipFile(system.ssp_path) as z:
        for name, comp in system.components.items():
            fmu = pathlib.Path(z.extract(comp.source, work / "fmus"))
            components[name] = Component(name=name, filename=fmu, modelDescription=read_model_description(fmu))
            variables[name] = {v.name: v for v in components[name].modelDescription.modelVariables}

    md = ModelDescription(fmiVersion="2.0", modelName=system.name,
                          instantiationToken="{" + f"container-{system.name}" + "}",
                          description=f"{system.name} as an fmpy container FMU")
    md.coSimulation = CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=internal_step)
    md.defaultExperiment = DefaultExperiment(startTime="0", stopTime=str(system.default_stop_time or 1.0),
                                             stepSize=str(internal_step))
    md.modelVariables.append(ModelVariable(name="time", type="Real", causality="independent",
                                           variability="continuous"))
    mappings = {}

    def container_variable(name, causality, variability, start=None, initial=None):
        v = ModelVariable(name=name, type="Real", causality=causality, variability=variability, initial=initial)
        v.start = start
        md.modelVariables.append(v)
        return v

    for name, value in system.system_parameters.items():
        v = container_variable(name, "parameter", "fixed", start=repr(value), initial="exact")
        mappings[v] = [(components[end.element], variables[end.element][end.name])
                       for start, end in system.connections if start.element is None and start.name == name]
    for element, comp in system.components.items():
        for var_name, value in comp.bindings.items():
            v = container_variable(f"{element}_{var_name}", "parameter", "fixed", start=repr(value), initial="exact")
            mappings[v] = [(components[element], variables[element][var_name])]
    for name in outputs:
        element, _, var_name = name.partition(".")
        v = container_variable(f"{element}_{var_name}", "output", "continuous", initial="calculated")
        mappings[v] = [(components[element], variables[element][var_name])]
        md.outputs.append(Unknown(variable=v))
        md.initialUnknowns.append(Unknown(variable=v))

    connections = [
        Connection(startElement=components[start.element],
                   startConnectors=[attrs.evolve(variables[start.element][start.name], type="Float64")],
                   endElement=components[end.element],
                   endConnectors=[attrs.evolve(variables[end.element][end.name], type="Float64")])
        for start, end in system.connections if start.element is not None
    ]
    configuration = Configuration(parallelDoStep=False, modelDescription=md,
                                  components=list(components.values()), connections=connections,
                                  variableMappings=mappings)
    unzipdir = work / "container"
    unzipdir.mkdir()
    create_container_fmu(configuration, unzipdir, pathlib.Path(path))
    return path
