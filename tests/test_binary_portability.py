"""Every built FMU binary and generated cdylib loads on any Linux with glibc ≥ 2.17.

Read with pyelftools from the ELF files themselves:
- the newest `GLIBC_x.y` version any symbol needs (`.gnu.version_r`) is ≤ 2.17, the
  manylinux2014 floor (RHEL/CentOS 7, Ubuntu 14.04 and later);
- an FMU binary exports exactly the 34 `fmi2*` functions of FMI 2.0 Co-Simulation (plus
  nothing else starting with `fmi`), and is linked with `-z nodelete` (DF_1_NODELETE), so
  that an importer unloading it cannot pull code from under a running thread-local
  destructor;
- a generated cdylib exports every function its C header declares;
- the generated Python extension module (the manylinux2014 wheel tests/python_module.py
  builds with `maturin build --zig`) needs at most glibc 2.17 too, and its wheel is
  tagged manylinux2014.
The FMUs are the ones `tests/fmu_builds.sh` built (build/fmus/<robot>/); the cdylibs are
built here by generated_model.build_crate (the same glibc-2.17 build as the FMUs).
"""

from __future__ import annotations

import io
import re
import zipfile
from pathlib import Path

import pytest
from elftools.elf.dynamic import DynamicSection
from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection

from generated_model import build_crate, generate_crate
from python_module import build_wheel, generate_project
from repo_paths import fmu_path
from robot_catalog import CHAINS

GLIBC_FLOOR = (2, 17)
DF_1_NODELETE = 0x8
# The FMI 2.0 Co-Simulation functions (fmi2Functions.h, common + CS): 34 in all.
FMI2_CS_FUNCTIONS = sorted("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate
fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split())
FMUS = [(robot, role) for robot in ("arm7", "panda", "ur5") for role in ("controller", "plant")]
# Every chain the Pinocchio agreement tests build (the builds are shared: same target dir).
CDYLIB_CHAINS = CHAINS


class ElfFacts:
    """What the loader needs from one shared library."""

    def __init__(self, data: bytes, label: str):
        elf = ELFFile(io.BytesIO(data))
        self.label = label
        self.glibc_versions: set[tuple[int, ...]] = set()
        self.exports: set[str] = set()
        self.flags_1 = 0
        for section in elf.iter_sections():
            if isinstance(section, GNUVerNeedSection):
                for _, auxiliaries in section.iter_versions():
                    for auxiliary in auxiliaries:
                        match = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", auxiliary.name)
                        if match:
                            self.glibc_versions.add(tuple(int(p) for p in match.group(1).split(".")))
            elif isinstance(section, DynamicSection):
                for tag in section.iter_tags():
                    if tag.entry.d_tag == "DT_FLAGS_1":
                        self.flags_1 = tag.entry.d_val
        dynsym = elf.get_section_by_name(".dynsym")
        assert dynsym is not None, f"{label}: no .dynsym"
        for symbol in dynsym.iter_symbols():
            if (symbol["st_shndx"] != "SHN_UNDEF" and symbol["st_info"]["type"] == "STT_FUNC"
                    and symbol["st_info"]["bind"] in ("STB_GLOBAL", "STB_WEAK")):
                self.exports.add(symbol.name)

    def newest_glibc(self) -> tuple[int, ...]:
        assert self.glibc_versions, f"{self.label}: needs no versioned glibc symbol at all?"
        return max(self.glibc_versions)


def fmu_binary(robot: str, role: str) -> ElfFacts:
    """binaries/linux64/<identifier>.so of a built FMU."""
    path = fmu_path(robot, role)
    identifier = f"{robot}_{role}"
    with zipfile.ZipFile(path) as archive:
        data = archive.read(f"binaries/linux64/{identifier}.so")
    return ElfFacts(data, f"{path.name}:binaries/linux64/{identifier}.so")


def version_text(version: tuple[int, ...]) -> str:
    return ".".join(map(str, version))


@pytest.mark.parametrize(("robot", "role"), FMUS, ids=lambda value: str(value))
def test_fmu_binary_needs_at_most_glibc_2_17(robot, role):
    facts = fmu_binary(robot, role)
    newest = facts.newest_glibc()
    assert newest <= GLIBC_FLOOR, f"{facts.label} needs GLIBC_{version_text(newest)}"


@pytest.mark.parametrize(("robot", "role"), FMUS, ids=lambda value: str(value))
def test_fmu_binary_exports_the_34_fmi2_functions_and_is_nodelete(robot, role):
    facts = fmu_binary(robot, role)
    fmi_exports = sorted(name for name in facts.exports if name.startswith("fmi"))
    assert len(FMI2_CS_FUNCTIONS) == 34
    assert fmi_exports == FMI2_CS_FUNCTIONS
    assert facts.flags_1 & DF_1_NODELETE, f"{facts.label} is not linked with -z nodelete"


@pytest.fixture(scope="module", params=CDYLIB_CHAINS, ids=lambda case: case.name)
def cdylib(request) -> tuple[ElfFacts, Path]:
    case = request.param
    crate_dir = generate_crate(case.urdf(), case.name, case.base, case.tip)
    library = build_crate(crate_dir)
    return ElfFacts(library.read_bytes(), str(library)), crate_dir


def test_generated_cdylib_needs_at_most_glibc_2_17(cdylib):
    facts, _ = cdylib
    newest = facts.newest_glibc()
    assert newest <= GLIBC_FLOOR, f"{facts.label} needs GLIBC_{version_text(newest)}"


def test_generated_cdylib_exports_its_header(cdylib):
    facts, crate_dir = cdylib
    # Every function declaration of the header: `<type> [*]name(` at the start of a line.
    declaration = re.compile(r"^[A-Za-z_][\w ]*?[\s*]([A-Za-z_]\w*)\s*\(", re.M)
    headers = sorted((crate_dir / "include").glob("*.h"))
    declared = {name for header in headers for name in declaration.findall(header.read_text())}
    assert declared, f"{crate_dir} has no header declaring a function"
    assert declared <= facts.exports, f"missing exports: {sorted(declared - facts.exports)}"


@pytest.fixture(scope="module")
def python_wheel() -> Path:
    case = next(case for case in CHAINS if case.name == "arm7")
    return build_wheel(generate_project(case.urdf(), case.name, case.base, case.tip), case.name)


def test_python_extension_needs_at_most_glibc_2_17(python_wheel):
    assert "manylinux2014_x86_64" in python_wheel.name, python_wheel.name
    with zipfile.ZipFile(python_wheel) as wheel:
        libraries = [n for n in wheel.namelist() if n.endswith(".so")]
        assert len(libraries) == 1, libraries
        facts = ElfFacts(wheel.read(libraries[0]), f"{python_wheel.name}:{libraries[0]}")
    newest = facts.newest_glibc()
    assert newest <= GLIBC_FLOOR, f"{facts.label} needs GLIBC_{version_text(newest)}"
    assert "PyInit_arm7_model" in facts.exports
