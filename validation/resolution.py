"""The resolution of the studies: every mesh and step setting of a quick and of a full run.

One frozen record carries what ``--quick`` changes, so a study takes ``resolution`` as an
argument (as pyclaw's ``setup(**options)`` does) and a test runs the same study cheaply:

>>> from validation.resolution import Resolution
>>> Resolution.quick().passages.hole_refine, Resolution.full().passages.hole_refine
(0, 1)

``Resolution.quick()`` and ``Resolution.full()`` are the report's ``--quick`` and default runs;
``dataclasses.replace`` gives a coarser one for a test.
"""
from __future__ import annotations

from dataclasses import dataclass

from flow2d.cases.buffer import ANNULUS_MAX_CFD_REYNOLDS, MAX_CFD_REYNOLDS
from flow2d.cases.grading import cells_per_radius_at
from flow2d.cases.valve import DEFAULT_CELLS_ACROSS as VALVE_CELLS_ACROSS

from validation.references.formulas import CREEPING_REYNOLDS

TRANSIENT_STEPS = 12
"""BDF2 steps of a transient march through maximum compression (a damping hole, the valve)."""
QUICK, FULL = "quick", "full"


@dataclass(frozen=True)
class SolverMeshes:
    """Meshes of the solver verification (flow2d against exact solutions).

    Attributes
    ----------
    exact_cells : int
        Cells across the pipe's radius and the annulus' gap of the exact-solution checks.
    exact_tolerance : float
        The discretisation error allowed on that mesh (absolute, of the relative error).
    manufactured_cells : tuple of int
        Cells per direction of the three manufactured-solution meshes, coarse to fine.
    """
    exact_cells: int
    exact_tolerance: float
    manufactured_cells: tuple[int, int, int]


@dataclass(frozen=True)
class PassageMeshes:
    """Meshes of each buffer passage alone at creeping flow.

    Attributes
    ----------
    hole_refine : int
        flow2d refine level of a hole between two chambers (16 cells per radius at 0).
    annulus_cells_across : int
        Cells across the annular gap.
    """
    hole_refine: int
    annulus_cells_across: int


@dataclass(frozen=True)
class FactorMeshes:
    """Meshes and Reynolds numbers of a calibration factor study (R_eff / R_HP with its GCI).

    Attributes
    ----------
    cells_per_radius : tuple of int
        The three mesh levels, fine to coarse (cells across a hole radius or the gap).
    curve_cells : int
        Cells per radius of the factor's curve against Re.
    reynolds_curve, annulus_reynolds_curve : tuple of float
        The Re of that curve for a hole and for the annulus (up to the steady solve's reach).
    """
    cells_per_radius: tuple[int, int, int]
    curve_cells: int
    reynolds_curve: tuple[float, ...]
    annulus_reynolds_curve: tuple[float, ...]


@dataclass(frozen=True)
class TransientMeshes:
    """Meshes and steps of the CFD at and through maximum compression.

    Attributes
    ----------
    instant_refine : int
        flow2d refine level of each passage's quasi-steady solve at maximum compression.
    hole_cells_per_radius : int or None
        Cells per radius of the damping hole's transient (None: flow2d's refine 0).
    hole_steps : int
        BDF2 steps of that transient.
    valve_cells_across, valve_steps : int
        Cells across the one-piece valve's annular gap, and its BDF2 steps.
    valve_early_start : bool
        Also march the valve from the Stokes field at the laminar limit.
    early_valve_cells_across : int
        Cells across the gap of that early-started valve.
    annulus_cells_across : int
        Cells across the gap of the annulus on its moving mesh (``hpbuffer cfd --transient``).
    """
    instant_refine: int
    hole_cells_per_radius: int | None
    hole_steps: int
    valve_cells_across: int
    valve_steps: int
    valve_early_start: bool
    early_valve_cells_across: int
    annulus_cells_across: int


@dataclass(frozen=True)
class Resolution:
    """Every resolution setting of a run (see the module).

    Attributes
    ----------
    name : str
        "quick" or "full" (recorded in outputs).
    solver : SolverMeshes
    passages : PassageMeshes
    calibration : FactorMeshes
    transient : TransientMeshes
    reynolds_landings : tuple of str or None
        The landings whose Reynolds numbers the report lays out (None: all).
    bottoming_masses_kg : tuple of float
        The vehicle masses at which the predictions section bisects each model's bottoming
        speed (the paper's 25 t +- 40 %).
    """
    name: str
    solver: SolverMeshes
    passages: PassageMeshes
    calibration: FactorMeshes
    transient: TransientMeshes
    reynolds_landings: tuple[str, ...] | None
    bottoming_masses_kg: tuple[float, ...] = (15000.0, 20000.0, 25000.0, 30000.0, 35000.0)

    @property
    def is_quick(self) -> bool:
        return self.name == QUICK

    @classmethod
    def quick(cls) -> Resolution:
        """Coarse meshes, fewer steps, two landings in the Reynolds section (under a minute)."""
        return cls(
            QUICK,
            SolverMeshes(16, 0.02, (8, 16, 32)),
            PassageMeshes(0, 16),
            FactorMeshes((12, 8, 6), 6, (CREEPING_REYNOLDS, 10.0, 30.0),
                         (CREEPING_REYNOLDS, 1.0, 3.0, 9.0)),
            TransientMeshes(0, 6, TRANSIENT_STEPS, 5, 6, False, 5, 8),
            ("variable_3ms", "variable_5ms"), (20000.0, 25000.0, 30000.0))

    @classmethod
    def full(cls) -> Resolution:
        """The report's default: refine 1 for the passages, the calibration's finest mesh
        below flow2d's direct-solver limit, the early-started valve."""
        return cls(
            FULL,
            SolverMeshes(32, 0.005, (12, 24, 48)),
            PassageMeshes(1, 32),
            # refine 1 and 0 and one level below (ratio sqrt(2) each); refine 2 would cross
            # flow2d.linear's direct-solver limit (60k unknowns)
            FactorMeshes((cells_per_radius_at(1), cells_per_radius_at(0), 11),
                         cells_per_radius_at(0),
                         (CREEPING_REYNOLDS, 10.0, 30.0, 100.0, MAX_CFD_REYNOLDS),
                         (CREEPING_REYNOLDS, 1.0, 3.0, 9.0, ANNULUS_MAX_CFD_REYNOLDS)),
            TransientMeshes(1, None, TRANSIENT_STEPS, VALVE_CELLS_ACROSS, TRANSIENT_STEPS, True,
                            5, 12),
            None)

    @classmethod
    def of(cls, quick: bool) -> Resolution:
        """``quick()`` or ``full()`` from a command's ``--quick`` flag."""
        return cls.quick() if quick else cls.full()
