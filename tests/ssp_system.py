"""Package controller + plant FMUs as an SSP (System Structure and Parameterization 1.0) archive.

This is the second coupling path: FMPy's own SSP master (`fmpy.ssp.simulate_ssp`)
instead of ours. Connections are the same name-based ones as in mil.cosim.
"""

from __future__ import annotations

import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from fmpy import read_model_description

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
TYPE_ELEMENT = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer", "Boolean": "Boolean"}


def _connectors(fmu: Path, connected_inputs: set[str]) -> list[str]:
    """Connector lines: every output, and only the *connected* inputs (FMPy 0.3.32's SSP master
    wires an unconnected input to the previous input's source, so none may be declared)."""
    lines = []
    for variable in read_model_description(str(fmu)).modelVariables:
        wanted = variable.causality == "output" or (variable.causality == "input" and variable.name in connected_inputs)
        if wanted and variable.type in TYPE_ELEMENT:
            lines.append(f'          <ssd:Connector name={quoteattr(variable.name)} kind="{variable.causality}">'
                         f"<ssc:{TYPE_ELEMENT[variable.type]}/></ssd:Connector>")
    return lines


def name_connections(controller_fmu: Path, plant_fmu: Path) -> list[tuple[str, str, str, str]]:
    """(startElement, startConnector, endElement, endConnector): plant outputs → same-named controller
    inputs, controller outputs → same-named plant inputs."""
    controller = {v.name: v.causality for v in read_model_description(str(controller_fmu)).modelVariables}
    plant = {v.name: v.causality for v in read_model_description(str(plant_fmu)).modelVariables}
    connections = [("plant", name, "controller", name) for name, causality in plant.items()
                   if causality == "output" and controller.get(name) == "input"]
    connections += [("controller", name, "plant", name) for name, causality in controller.items()
                    if causality == "output" and plant.get(name) == "input"]
    return connections


def write_ssp(path: Path, controller_fmu: Path, plant_fmu: Path) -> Path:
    """Write path (.ssp) holding SystemStructure.ssd and both FMUs under resources/."""
    components = {"controller": controller_fmu, "plant": plant_fmu}
    connections = name_connections(controller_fmu, plant_fmu)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<ssd:SystemStructureDescription xmlns:ssd="{SSD}" xmlns:ssc="{SSC}" version="1.0" name="robot">',
             '  <ssd:System name="robot">', "    <ssd:Elements>"]
    for name, fmu in components.items():
        lines.append(f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" '
                     f'source="resources/{fmu.name}">')
        connected = {end for _, _, element, end in connections if element == name}
        lines += ["        <ssd:Connectors>", *_connectors(fmu, connected), "        </ssd:Connectors>", "      </ssd:Component>"]
    lines += ["    </ssd:Elements>", "    <ssd:Connections>"]
    for start_element, start_connector, end_element, end_connector in connections:
        lines.append(f'      <ssd:Connection startElement="{start_element}" startConnector={quoteattr(start_connector)} '
                     f'endElement="{end_element}" endConnector={quoteattr(end_connector)}/>')
    lines += ["    </ssd:Connections>", "  </ssd:System>", "</ssd:SystemStructureDescription>", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("SystemStructure.ssd", "\n".join(lines))
        for fmu in components.values():
            archive.write(fmu, f"resources/{fmu.name}")
    return path
