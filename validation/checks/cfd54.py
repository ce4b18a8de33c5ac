"""The paper's 54 MPa check (Sec. 4, Fig. 10) as checks: CFD and calibrated lumped model at
maximum compression, against each other and the paper's Fluent peak.

At maximum compression every flow is zero, so the quasi-steady CFD p_lower is P1, the lumped gas
pressure: comparing the two there is a hydrostatic consistency check, not a CFD validation
(``cfd54.hydrostatic_consistency``, and ``cfd54.hydrostatic_cfd_vs_paper``, which repeats
``cfd54.lumped_vs_paper``: both non-gating). The gating 3 % check ``cfd54.lumped_vs_paper``
tests the stroke the calibrated model reaches. The transient CFD of a damping hole carries the
oil's inertia: the lumped model with the inertance fitted to that same transient is its fit
residual (``cfd54.inertance_fit_residual``, 1 %), and the fitted factor c must lie between the
plug-flow and developed-flow inertances of a round pipe, 1 and 4/3
(``cfd54.inertance_factor_bounds``, independent of the fit).
"""
from __future__ import annotations

from lumped.passages import DEVELOPED_PIPE_ENERGY_FACTOR

from validation.calibration.inertance import InertialLumped
from validation.checks.record import Check, make_check, not_gating
from validation.studies.cfd54 import Cfd54Result
from validation.studies.cfd54_physical import PhysicalCfd54Result

AGREEMENT_TOLERANCE = 0.01
PAPER_TOLERANCE = 0.03
PAPER_SOURCE = "paper Sec. 4, Fig. 10 (Fluent, t = 0.135 s) and Sec. 6 (2): about 54 MPa"


def checks(r: Cfd54Result) -> tuple[Check, ...]:
    """The hydrostatic consistency of CFD and calibrated lumped p_lower at maximum compression
    (zero flow), the lumped p_lower against the paper's 54 MPa, the transient CFD against the
    paper, the inertance's fit residual and bounds, plus the non-gating size of what the
    quasi-steady CFD leaves out."""
    inertia = r.inertial_dp_upstream_Pa + r.inertial_dp_downstream_Pa
    return (
        make_check("cfd54.hydrostatic_consistency", "hydrostatic consistency check: CFD p_lower "
                   "at maximum compression (zero flow) vs calibrated lumped p_lower",
                   r.cfd_p_lower_Pa, r.lumped_p_lower_Pa,
                   "calibrated lumped model (validation.studies.cfd54)", AGREEMENT_TOLERANCE,
                   unit="Pa",
                   gating=False,
                   note=f"non-gating: a hydrostatic consistency check, not a CFD validation. At "
                        f"t = {r.time_s:.5f} s every flow is zero, so both sides equal P1 = "
                        f"{r.p_upper_Pa / 1e6:.4f} MPa (CFD dP of the passages "
                        f"{(r.cfd_p_lower_Pa - r.p_upper_Pa) / 1e3:.4g} kPa); the stroke the "
                        "calibrated model reaches is tested by cfd54.lumped_vs_paper"),
        make_check("cfd54.hydrostatic_cfd_vs_paper", "hydrostatic consistency check: CFD "
                   "p_lower at maximum compression (zero flow) vs the paper's Fluent peak",
                   r.cfd_p_lower_Pa, r.paper_Pa, PAPER_SOURCE, PAPER_TOLERANCE,
                   unit="Pa", gating=False,
                   note="non-gating: at zero flow the CFD p_lower is P1, the lumped gas "
                        "pressure, so this repeats the gating cfd54.lumped_vs_paper (one number, "
                        "counted once in the verdict)"),
        make_check("cfd54.lumped_vs_paper", "calibrated lumped p_lower at maximum compression vs "
                   "the paper's Fluent peak", r.lumped_p_lower_Pa, r.paper_Pa, PAPER_SOURCE,
                   PAPER_TOLERANCE, unit="Pa"),
        *_transient_checks(r, inertia),
    )


def _transient_checks(r: Cfd54Result, inertia_Pa: float) -> tuple:
    """The transient CFD against the paper (gating) and against the quasi-steady lumped model
    (non-gating: the lumped model has no oil inertia); the inertance's fit residual and the
    fitted c against the plug-flow and developed-flow bounds (gating)."""
    if r.transient is None:
        return ()
    return _quasi_steady_transient_checks(r, inertia_Pa) + (_fit_residual_check(r),
                                                            _factor_bounds_check(r))


def _fit_residual_check(r: Cfd54Result):
    """Transient CFD p_lower vs the lumped model with the inertance fitted to that transient
    (gating, 1 %): a fit residual, the law R Q + I dQ/dt carried a few steps past its fit."""
    i = r.inertial
    return make_check(
        "cfd54.inertance_fit_residual", "fit residual of the oil inertance: transient CFD "
        "p_lower at maximum compression vs the lumped p_lower with the inertance fitted to that "
        "transient", r.transient_p_lower_Pa,
        i.p_lower_Pa, "lumped model with the oil inertance (validation.calibration.inertance)",
        AGREEMENT_TOLERANCE, unit="Pa",
        note=(f"a fit residual, not an independent measurement: lumped factors {factors_text(i)} "
              f"from {i.source}; this transient's "
              f"c = {i.fit.factor:.4f} x rho L/A fitted over t = {i.fit.window_s[0]:.6f}-"
              f"{i.fit.window_s[1]:.6f} s ({len(i.fit.fit_times_s)} instants of the transient), "
              f"checked at t_max = {r.time_s:.6f} s (transient CFD) and at the inertial "
              f"landing's own maximum compression t = {i.time_s:.5f} s (lumped, inertial part of "
              f"P2 {i.inertial_dp_Pa / 1e6:+.3f} MPa; added mass {i.added_mass_kg:.0f} kg; energy "
              f"residual {i.energy_residual:.1e}); for the P_n -> P_1 group the CFD side carries "
              f"the plug estimate {r.inertial_dp_downstream_Pa / 1e6:+.3f} MPa, the lumped model "
              f"its slow-change value {i.spool_group_dp_Pa / 1e6:+.3f} MPa (the one-piece valve "
              "resolves it: cfd54.valve_downstream_inertia); the fitted c is held against its "
              "bounds by cfd54.inertance_factor_bounds"))


def _factor_bounds_check(r: Cfd54Result):
    """The fitted c between the plug-flow (1) and developed-flow (4/3) inertances of a round
    pipe (gating; independent of the fit's residual)."""
    fit = r.inertial.fit
    return make_check(
        "cfd54.inertance_factor_bounds", "inertance factor c fitted to the damping-hole "
        "transient: between plug flow (1) and developed laminar flow (4/3)", fit.factor,
        0.5 * (1.0 + DEVELOPED_PIPE_ENERGY_FACTOR), "the oil's kinetic energy in a round pipe, "
        "(1/2) I Q^2: I = rho L/A for plug flow, 4/3 of it for the developed (Hagen-Poiseuille) "
        "profile", 0.5 * (DEVELOPED_PIPE_ENERGY_FACTOR - 1.0), kind="absolute",
        note=f"c = {fit.factor:.4f} (pointwise {min(fit.pointwise_factors):.3f}-"
             f"{max(fit.pointwise_factors):.3f}): a deceleration from a steady profile acts "
             "first on a uniform core (c -> 1) and tends to the developed profile's 4/3 on the "
             "hole's viscous time a^2/nu")


def _quasi_steady_transient_checks(r: Cfd54Result, inertia_Pa: float) -> tuple:
    note = (f"transient CFD dP of the P2 -> Pn group at t_max {r.transient_group_dp_Pa / 1e6:+.3f}"
            f" MPa (plug-flow estimate rho L/A dQ/dt {r.inertial_dp_upstream_Pa / 1e6:+.3f} MPa, "
            f"developed-flow limit 4/3 of it); the P_n -> P_1 group adds "
            f"{r.inertial_dp_downstream_Pa / 1e6:+.3f} MPa (plug estimate)")
    return (
        make_check("cfd54.transient_vs_paper", "transient CFD p_lower at maximum compression vs "
                   "the paper's Fluent peak", r.transient_p_lower_Pa, r.paper_Pa, PAPER_SOURCE,
                   PAPER_TOLERANCE, unit="Pa", note=note),
        make_check("cfd54.oil_inertia", "transient CFD p_lower (oil inertia included) vs the "
                   "quasi-steady lumped p_lower", r.transient_p_lower_Pa, r.lumped_p_lower_Pa,
                   "lumped model (quasi-steady, no oil inertia)", AGREEMENT_TOLERANCE, unit="Pa",
                   gating=False, note="the oil in the passages decelerates with the stroke: "
                   f"{inertia_Pa / 1e6:+.3f} MPa by the plug estimate, which neither eq. 7 nor a "
                   "quasi-steady solve contains. " + note),
    )


def factors_text(i: InertialLumped) -> str:
    """"inner_holes c = 1.2345, ..." of the inertance factors the inertial landing ran."""
    return ", ".join(f"{name} c = {c:.4f}" for name, c in i.factors)


def physical_checks(r: PhysicalCfd54Result) -> tuple[Check, ...]:
    """The maximum compression of a physical buffer (no laminar calibration): the CFD p_lower
    at the lumped flows against the lumped one (gating, 1 %), the lumped p_lower against the
    hydrostatic value across the damping group, P_n plus the oil's deceleration (gating, 1 %),
    and the paper's Fluent peak (not gating: its laminar model's landing). Each hole set's drop
    at this instant against the CFD is section stroke's (its 100 % instant), counted there."""
    drops = "; ".join(_drop_text(g) for g in r.groups)
    return (
        make_check("cfd54.max_compression_cfd_vs_lumped", "CFD p_lower at the physical "
                   "landing's maximum compression (P1 + each group's CFD dP at the lumped flows) "
                   "vs the lumped p_lower", r.cfd_p_lower_Pa, r.lumped_p_lower_Pa,
                   "physical lumped model (validation.studies.cfd54_physical)",
                   AGREEMENT_TOLERANCE, unit="Pa",
                   note=f"t = {r.time_s:.5f} s, P1 = {r.p_gas_Pa / 1e6:.4f} MPa; {drops}; CFD "
                        f"points above flow2d's laminar reach from {r.cfd_table_file}"),
        make_check("cfd54.max_compression_hydrostatic", "lumped p_lower at the physical "
                   "landing's maximum compression vs the hydrostatic value",
                   r.lumped_p_lower_Pa, r.hydrostatic_p_lower_Pa, "hydrostatics at zero stroke "
                   "speed across the damping holes: P_n plus the oil's deceleration "
                   "rho L/A dQ/dt of the P_2 -> P_n group (plug flow)", AGREEMENT_TOLERANCE,
                   unit="Pa",
                   note=f"P_n {r.p_inner_Pa / 1e6:.4f} MPa, deceleration "
                        f"{r.inertial_dp_upstream_Pa / 1e6:+.4f} MPa (not in the quasi-steady "
                        "physical model); P_n is not the gas pressure: the spool still moves at "
                        f"{r.spool_velocity_m_s:+.4f} m/s and drives flow through P_n -> P_1 "
                        f"({(r.p_inner_Pa - r.p_gas_Pa) / 1e6:+.4f} MPa, checked against the "
                        "CFD by cfd54.max_compression_cfd_vs_lumped and, per hole set, by "
                        "section stroke at 100 % of t_max)"),
        not_gating(make_check("cfd54.max_compression_vs_paper", "lumped p_lower at the "
                              "physical landing's maximum compression vs the paper's Fluent peak",
                              r.lumped_p_lower_Pa, r.paper_Pa, PAPER_SOURCE, PAPER_TOLERANCE,
                              unit="Pa"),
                   "the paper's 54 MPa is the maximum compression of its laminar model's "
                   "landing (stroke 0.203 m), not of this buffer's"),
    )


def _drop_text(g) -> str:
    """"P_n -> P_1 lumped 469.7 kPa, CFD 444.8 kPa (spool_holes Re = 1.07e+03, openfoam)"."""
    where = (f" ({g.passage} Re = {g.point.reynolds:.3g}, {g.point.source})"
             if g.point is not None else " (no flow)")
    return f"{g.group} lumped {g.lumped_dp_Pa / 1e3:.4g} kPa, CFD {g.cfd_dp_Pa / 1e3:.4g} kPa{where}"
