"""Write an :class:`OrificeWedgeCase` as an OpenFOAM case folder, and read its parameters back.

The folder holds everything blockMesh and simpleFoam need, and ``hpbuffer_case.json``: the
case's parameters (SI units, the node lines included), from which the reader computes ΔP, R,
C_d and Re without parsing OpenFOAM's dictionaries.
"""
from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

from flow2d.errors import CaseError
from flow2d.openfoam.blockmesh import WedgeMesh, block_entries
from flow2d.openfoam.case import (CASE_FILE, InletProfile, MeshFamily, OrificeWedgeCase,
                                  Turbulence)
from flow2d.openfoam.dictionaries import (control_dict, fv_schemes, fv_solution, pressure_field,
                                          transport_properties, turbulence_fields,
                                          turbulence_properties, velocity_field)
from flow2d.openfoam.foamfile import write_foam_file

CASE_FILE_VERSION = 1


def write_case(case: OrificeWedgeCase, folder: Path) -> Path:
    """Write the complete case into ``folder`` (created; an existing case there is replaced
    file by file, earlier results are not removed: use a fresh folder per run)."""
    folder = Path(folder)
    zero = folder / "0"
    write_system_and_constant(case, folder)
    write_foam_file(zero / "U", "volVectorField", velocity_field(case))
    write_foam_file(zero / "p", "volScalarField", pressure_field(case))
    if case.turbulence is Turbulence.K_OMEGA_SST:
        for name, field in turbulence_fields(case).items():
            write_foam_file(zero / name, "volScalarField", field)
    (folder / CASE_FILE).write_text(json.dumps(case_record(case), indent=1), encoding="utf-8")
    return folder


def write_system_and_constant(case, folder: Path) -> None:
    """system/ (blockMeshDict, controlDict for simpleFoam, fvSchemes, fvSolution) and
    constant/ of a wedge case (the orifice's or the annulus': its mesh, turbulence, iterations
    and viscosity)."""
    system, constant = Path(folder) / "system", Path(folder) / "constant"
    write_foam_file(system / "blockMeshDict", "dictionary", block_entries(case.mesh))
    write_foam_file(system / "controlDict", "dictionary",
                    control_dict(case, "simpleFoam", case.max_iterations, 1))
    write_foam_file(system / "fvSchemes", "dictionary", fv_schemes(case, transient=False))
    write_foam_file(system / "fvSolution", "dictionary", fv_solution(case))
    write_foam_file(constant / "transportProperties", "dictionary", transport_properties(case))
    write_foam_file(constant / "turbulenceProperties", "dictionary", turbulence_properties(case))


def case_record(case: OrificeWedgeCase) -> dict:
    """The case as JSON-ready data (enums as their values)."""
    record = asdict(case)
    record.update(turbulence=case.turbulence.value, inlet_profile=case.inlet_profile.value,
                  mesh_family=case.mesh_family.value, cells=case.cells,
                  case_file_version=CASE_FILE_VERSION)
    return record


def read_case(folder: Path) -> OrificeWedgeCase:
    """The case written into ``folder`` by :func:`write_case`.

    Raises
    ------
    CaseError
        If ``folder`` holds no ``hpbuffer_case.json`` or it is not one this version wrote.
    """
    path = Path(folder) / CASE_FILE
    if not path.is_file():
        raise CaseError(f"{folder} is not an hpbuffer OpenFOAM case (no {CASE_FILE})")
    record = json.loads(path.read_text(encoding="utf-8"))
    if record.pop("case_file_version", None) != CASE_FILE_VERSION:
        raise CaseError(f"{path}: written by another version (case_file_version "
                        f"{CASE_FILE_VERSION} expected)")
    record.pop("cells")
    mesh = record.pop("mesh")
    mesh = WedgeMesh(**{k: tuple(v) if isinstance(v, list) else v for k, v in mesh.items()})
    return OrificeWedgeCase(**record | {"mesh": mesh,
                                        "turbulence": Turbulence(record["turbulence"]),
                                        "inlet_profile": InletProfile(record["inlet_profile"]),
                                        "mesh_family": MeshFamily(record["mesh_family"])})
