"""Compile the toy point-mass plant and PD controller FMUs (point_mass.c) with the system C compiler."""

from __future__ import annotations

import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy

SOURCE = Path(__file__).with_name("point_mass.c")
VARIABLES = {
    # name, causality, variability, start (None = no start, computed output)
    "plant": [("q[1]", "output", "continuous", None), ("dq[1]", "output", "continuous", None),
              ("tau[1]", "input", "continuous", 0.0), ("q0[1]", "parameter", "fixed", 0.0),
              ("mass", "parameter", "fixed", 2.0)],
    "controller": [("q[1]", "input", "continuous", 0.0), ("dq[1]", "input", "continuous", 0.0),
                   ("p_d[1]", "input", "continuous", 0.0), ("tau[1]", "output", "continuous", None),
                   ("kp[1]", "parameter", "tunable", 100.0), ("kd[1]", "parameter", "tunable", 20.0)],
}


def _model_description(identifier: str, role: str) -> str:
    rows, outputs = [], []
    for reference, (name, causality, variability, start) in enumerate(VARIABLES[role]):
        initial = ' initial="calculated"' if start is None else (' initial="exact"' if causality == "parameter" else "")
        start_attribute = "" if start is None else f' start="{start}"'
        rows.append(f'    <ScalarVariable name="{name}" valueReference="{reference}" causality="{causality}" '
                    f'variability="{variability}"{initial}><Real{start_attribute}/></ScalarVariable>')
        if causality == "output":
            outputs.append(f'      <Unknown index="{reference + 1}"/>')
    return "\n".join([
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<fmiModelDescription fmiVersion="2.0" modelName="{identifier}" guid="{{toy-{role}}}" '
        'variableNamingConvention="structured" numberOfEventIndicators="0">',
        f'  <CoSimulation modelIdentifier="{identifier}" canHandleVariableCommunicationStepSize="true"/>',
        "  <ModelVariables>", *rows, "  </ModelVariables>",
        "  <ModelStructure>", "    <Outputs>", *outputs, "    </Outputs>",
        "    <InitialUnknowns>", *outputs, "    </InitialUnknowns>", "  </ModelStructure>",
        "</fmiModelDescription>", ""])


def build_toy_fmu(role: str, out_dir: Path) -> Path:
    """out_dir/toy_<role>.fmu, compiled from point_mass.c with -DTOY_<ROLE>."""
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        raise RuntimeError("no C compiler (cc) to build the toy FMUs")
    identifier = f"toy_{role}"
    staging = out_dir / identifier
    binary_dir = staging / "binaries" / "linux64"
    binary_dir.mkdir(parents=True, exist_ok=True)
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run([compiler, "-shared", "-fPIC", "-O2", "-Wall", "-Werror", f"-I{headers}",
                    f"-DTOY_{role.upper()}", str(SOURCE), "-o", str(binary_dir / f"{identifier}.so")],
                   check=True, capture_output=True, text=True)
    (staging / "modelDescription.xml").write_text(_model_description(identifier, role))
    fmu = out_dir / f"{identifier}.fmu"
    with zipfile.ZipFile(fmu, "w") as archive:
        for file in staging.rglob("*"):
            if file.is_file():
                archive.write(file, file.relative_to(staging))
    return fmu
