"""The dictionaries of an orifice wedge case (system/, constant/, 0/), as plain dicts.

Numerics (why these): SIMPLEC (``consistent yes``) with the momentum equation relaxed by 0.9
and no pressure relaxation, the usual steady incompressible set-up; second-order central
convection (``Gauss linear``, as flow2d's) for laminar flow, ``linearUpwind`` for the
turbulent case and first-order-bounded limitedLinear for k and omega; GAMG for p. The
transient fallback (pimpleFoam) uses second-order backward time stepping with a Courant
number below 0.5.
"""
from __future__ import annotations

import math
import signal

from flow2d.openfoam.blockmesh import PATCHES
from flow2d.openfoam.case import (C_MU, INLET_MIXING_LENGTH_PER_DIAMETER,
                                  INLET_TURBULENCE_INTENSITY, MONITORS, InletProfile,
                                  OrificeWedgeCase, Turbulence)

WRITE_PRECISION = 14
# Residual targets that stop SIMPLE only at round-off: the runner stops it once R has settled
# (by STOP_SIGNAL, on which OpenFOAM writes the fields and exits) or max_iterations is reached.
RESIDUAL_FLOOR = 1e-12
STOP_SIGNAL = signal.SIGUSR2
PIMPLE_MAX_COURANT = 0.5
# Spalding's law of the wall: one profile from the viscous sublayer to the log layer, so the
# wall treatment holds whatever y+ the mesh gives (flow2d's mesh puts the first cells at y+ 3-15
# at Re 1e4, in the buffer layer; the wall-resolved family below 2); omegaWallFunction blends
# its viscous and log values likewise.
NUT_WALL_FUNCTION = "nutUSpaldingWallFunction"


def control_dict(case: OrificeWedgeCase, application: str, end_time: float,
                 delta_t: float) -> dict:
    """controlDict: run ``application`` to ``end_time`` with the monitors of ``MONITORS``
    (and y+ for the turbulent case); ``STOP_SIGNAL`` makes it write and stop."""
    functions = {name: _monitor(patch, operation, field)
                 for name, (patch, operation, field) in MONITORS.items()}
    if case.turbulence is Turbulence.K_OMEGA_SST:
        functions["y_plus"] = {"type": "yPlus", "libs": ("fieldFunctionObjects",),
                               "writeControl": "writeTime"}
    transient = application == "pimpleFoam"
    entries = {"application": application, "startFrom": "latestTime", "startTime": 0,
               "stopAt": "endTime", "endTime": end_time, "deltaT": delta_t,
               "writeControl": "adjustableRunTime" if transient else "timeStep",
               "writeInterval": end_time if transient else int(end_time), "purgeWrite": 0,
               "writeFormat": "ascii", "writePrecision": WRITE_PRECISION,
               "writeCompression": "off", "timeFormat": "general", "timePrecision": 12,
               "runTimeModifiable": False}
    if transient:
        entries.update({"adjustTimeStep": True, "maxCo": PIMPLE_MAX_COURANT})
    entries["OptimisationSwitches"] = {"stopAtWriteNowSignal": int(STOP_SIGNAL)}
    entries["functions"] = functions
    return entries


def _monitor(patch: str, operation: str, field: str) -> dict:
    return {"type": "surfaceFieldValue", "libs": ("fieldFunctionObjects",),
            "writeControl": "timeStep", "writeInterval": 1, "log": False, "writeFields": False,
            "regionType": "patch", "name": patch, "operation": operation, "fields": (field,)}


def fv_schemes(case: OrificeWedgeCase, transient: bool) -> dict:
    """fvSchemes (see the module docstring)."""
    laminar = case.turbulence is Turbulence.LAMINAR
    div = {"default": "none",
           "div(phi,U)": "bounded Gauss linear" if laminar else
           "bounded Gauss linearUpwind grad(U)",
           "div((nuEff*dev2(T(grad(U)))))": "Gauss linear"}
    if not laminar:
        div.update({"div(phi,k)": "bounded Gauss limitedLinear 1",
                    "div(phi,omega)": "bounded Gauss limitedLinear 1"})
    if transient:
        div = {k: v.replace("bounded ", "") for k, v in div.items()}
    return {"ddtSchemes": {"default": "backward" if transient else "steadyState"},
            "gradSchemes": {"default": "Gauss linear"}, "divSchemes": div,
            "laplacianSchemes": {"default": "Gauss linear corrected"},
            "interpolationSchemes": {"default": "linear"},
            "snGradSchemes": {"default": "corrected"}, "wallDist": {"method": "meshWave"}}


def fv_solution(case: OrificeWedgeCase) -> dict:
    """fvSolution: solvers, SIMPLE and PIMPLE controls, relaxation."""
    transported = "(U|k|omega)" if case.turbulence is Turbulence.K_OMEGA_SST else "U"
    momentum = {"solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-14,
                "relTol": 0.1}
    pressure = {"solver": "GAMG", "smoother": "GaussSeidel", "tolerance": 1e-14, "relTol": 0.01}
    residuals = {"p": RESIDUAL_FLOOR, transported: RESIDUAL_FLOOR}
    return {"solvers": {"p": pressure, "pFinal": {**pressure, "relTol": 0.0},
                        f'"{transported}"': momentum,
                        f'"{transported}Final"': {**momentum, "relTol": 0.0}},
            "SIMPLE": {"nNonOrthogonalCorrectors": 0, "consistent": True,
                       "residualControl": {f'"{k}"' if "|" in k else k: v
                                           for k, v in residuals.items()}},
            "PIMPLE": {"nOuterCorrectors": 1, "nCorrectors": 2, "nNonOrthogonalCorrectors": 0},
            "relaxationFactors": {"equations": {"U": 0.9, '".*"': 0.9}}}


def transport_properties(case: OrificeWedgeCase) -> dict:
    return {"transportModel": "Newtonian", "nu": case.kinematic_viscosity_m2_s}


def turbulence_properties(case: OrificeWedgeCase) -> dict:
    if case.turbulence is Turbulence.LAMINAR:
        return {"simulationType": "laminar"}
    return {"simulationType": "RAS",
            "RAS": {"RASModel": "kOmegaSST", "turbulence": "on", "printCoeffs": "off"}}


def inlet_face_velocities_m_s(case: OrificeWedgeCase) -> list[float]:
    """Axial velocity of each inlet face, in blockMesh's order (increasing r), m/s.

    Developed: the mean of 2 U (1 - r^2/Rc^2) over the face's annulus r_j < r < r_j+1,
    2 U (1 - (r_j^2 + r_j+1^2) / (2 Rc^2)), so the faces carry Q exactly (their areas are
    proportional to r_j+1^2 - r_j^2 on the wedge as on the full circle). Plug: U.
    """
    r = [x for x in case.mesh.r_nodes_m if x <= case.chamber_radius_m]
    u = case.inlet_velocity_m_s
    if case.inlet_profile is InletProfile.PLUG:
        return [u] * (len(r) - 1)
    rc2 = case.chamber_radius_m**2
    return [2.0 * u * (1.0 - (r0 * r0 + r1 * r1) / (2.0 * rc2)) for r0, r1 in zip(r, r[1:])]


def boundary_field(specific: dict, patches: dict = PATCHES) -> dict:
    """boundaryField: the wedge and empty patches of ``patches`` (the orifice's by default) from
    their type, the rest from ``specific``."""
    out = {}
    for name, (kind, _) in patches.items():
        out[name] = {"type": kind} if kind in ("wedge", "empty") else specific[name]
    return out


def velocity_field(case: OrificeWedgeCase) -> dict:
    values = inlet_face_velocities_m_s(case)
    inlet = {"type": "fixedValue", "value": "nonuniform List<vector> " + str(len(values)) + " " +
             "(" + " ".join(f"({float(u)!r} 0 0)" for u in values) + ")"}
    outlet = ({"type": "zeroGradient"} if case.turbulence is Turbulence.LAMINAR else
              {"type": "inletOutlet", "inletValue": "uniform (0 0 0)", "value": "uniform (0 0 0)"})
    walls = {"type": "noSlip"}
    return {"dimensions": "[0 1 -1 0 0 0 0]", "internalField": "uniform (0 0 0)",
            "boundaryField": boundary_field({"inlet": inlet, "outlet": outlet,
                                                   "hole_wall": walls, "wall": walls})}


def pressure_field(case: OrificeWedgeCase) -> dict:
    zero_gradient = {"type": "zeroGradient"}
    return {"dimensions": "[0 2 -2 0 0 0 0]", "internalField": "uniform 0",
            "boundaryField": boundary_field({
                "inlet": zero_gradient, "outlet": {"type": "fixedValue", "value": "uniform 0"},
                "hole_wall": zero_gradient, "wall": zero_gradient})}


def inlet_turbulence(case: OrificeWedgeCase) -> tuple[float, float]:
    """(k in m^2/s^2, omega in 1/s) on the inlet: k = 1.5 (I U)^2, omega = k^0.5 / (C_mu^0.25 l)."""
    k = 1.5 * (INLET_TURBULENCE_INTENSITY * case.inlet_velocity_m_s) ** 2
    mixing_length = INLET_MIXING_LENGTH_PER_DIAMETER * 2.0 * case.chamber_radius_m
    return k, math.sqrt(k) / (C_MU**0.25 * mixing_length)


def turbulence_fields(case: OrificeWedgeCase) -> dict[str, dict]:
    """0/k, 0/omega and 0/nut of the k-omega SST case (wall functions on both walls:
    kqRWallFunction, omegaWallFunction and NUT_WALL_FUNCTION)."""
    k, omega = inlet_turbulence(case)
    fields = {}
    for name, value, wall, dims in (("k", k, "kqRWallFunction", "[0 2 -2 0 0 0 0]"),
                                    ("omega", omega, "omegaWallFunction", "[0 0 -1 0 0 0 0]")):
        uniform = f"uniform {value!r}"
        boundary = boundary_field({
            "inlet": {"type": "fixedValue", "value": uniform},
            "outlet": {"type": "inletOutlet", "inletValue": uniform, "value": uniform},
            "hole_wall": {"type": wall, "value": uniform},
            "wall": {"type": wall, "value": uniform}})
        fields[name] = {"dimensions": dims, "internalField": uniform, "boundaryField": boundary}
    calculated = {"type": "calculated", "value": "uniform 0"}
    wall_nut = {"type": NUT_WALL_FUNCTION, "value": "uniform 0"}
    fields["nut"] = {"dimensions": "[0 2 -1 0 0 0 0]", "internalField": "uniform 0",
                     "boundaryField": boundary_field({
                         "inlet": calculated, "outlet": calculated, "hole_wall": wall_nut,
                         "wall": wall_nut})}
    return fields
