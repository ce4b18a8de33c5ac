"""Checks of the physical model's sections: the fidelity ladder, the physical refit at 3 m/s and
the predictions nobody fitted.

The ladder's checks gate, each against an independent reference: energy conservation, the
Bernoulli bound of a jet, CoolProp's isentrope (an entropy flash, not the integrated
temperature), the second law for a gas that gives heat to a cooler wall, the touchdown state
of compressible oil, how fast mass conservation lets the oil's pressure rise, and the rigid
oil as the limit of stiff oil. The comparisons with the paper's numbers do not gate: the
refit's targets are what the orifice law cannot all meet (a limit of the model, stated with
its reason), and the 5 m/s numbers are contradicted by the paper's own data.
"""
from __future__ import annotations

from lumped.real_gas import isentrope_state

from validation.checks.record import Check, make_check
from validation.studies.ladder import (STIFF_OIL_FACTOR, LadderResult, RungLanding,
                                       first_force_peak, rungs_from)
from validation.studies.physical_fit import PhysicalFitResult
from validation.studies.predictions import PHYSICAL, PredictionsResult

ENERGY_RESIDUAL_MAX = 1e-6
"""Of the landing energy, as every landing of the lumped model (docs/model.md, "Numerics")."""
BERNOULLI_LIMIT = 1.0
ISENTROPE_TOLERANCE = 1e-5
"""The adiabatic gas against CoolProp's isentrope at its density (the landings integrate at
rtol 1e-7; an adiabatic landing follows the isentrope to 5e-7, tests/lumped)."""
SECOND_LAW_TOLERANCE = 1e-6
TOUCHDOWN_TOLERANCE = 1e-9
RIGID_LIMIT_TOLERANCE = 1e-3
"""The stiff oil's headline metrics against the rigid rung's: the oil's compression shrinks as
1/K (6.4e-5 of the force at 1e4 K; the compressible rung itself differs by 3-29 %)."""
ORIFICE_RUNGS = rungs_from("orifice")
LIMITS_5MS = (("p_lower_max_Pa", "p_oil_max_Pa", "Pa"), ("overload_max_g", "overload_max_g", "g"))
"""(model metric, reported metric of [landing_5ms_variable], unit) compared at 5 m/s."""
PAPER_5MS_TOLERANCE = 0.20


def _tag(landing: RungLanding) -> str:
    return f"ladder.{landing.rung}_{landing.v0_m_s:g}ms"


def ladder_checks(result: LadderResult) -> tuple[Check, ...]:
    """Every rung's energy balance and Bernoulli bound, the real gas against CoolProp and the
    second law, the compressible oil at and after touchdown, and the rigid-oil limit."""
    out = []
    for landing in result.landings:
        out.append(make_check(
            f"{_tag(landing)}.energy_residual", "energy residual",
            landing.metrics.energy_residual, ENERGY_RESIDUAL_MAX,
            "energy conservation: |landing energy - stored - dissipated - mechanical| / landing "
            "energy", 0.0, "bound"))
        if landing.rung in ORIFICE_RUNGS:
            out.append(make_check(
                f"{_tag(landing)}.hole_velocity_over_bernoulli_max",
                "hole_velocity_over_bernoulli_max", landing.bernoulli_ratio_max, BERNOULLI_LIMIT,
                "Bernoulli: a passage's mean velocity cannot exceed sqrt(2 dP / rho)", 0.0,
                "bound"))
        out.extend(gas_checks(landing))
    out.extend(_oil_checks(result))
    out.extend(_rigid_limit_checks(result))
    return tuple(out)


def gas_checks(landing: RungLanding) -> list[Check]:
    """The real gas at the maximum stroke against CoolProp's isentrope (no heat) or the second
    law's bracket (heat q per kg given to a wall cooler than the gas: ds = -dq/T with T between
    the wall's and the gas's highest temperature, so s0 - q/T_w <= s <= s0 - q/T_max)."""
    gas = landing.gas
    if gas is None:
        return []
    start = (gas.initial_pressure_Pa, gas.wall_temperature_K, gas.density_kg_m3)
    if gas.heat_to_wall_J == 0.0:
        isentrope, _ = isentrope_state(*start)
        return [make_check(
            f"{_tag(landing)}.p_gas_at_max_stroke_Pa", "p_gas at the maximum stroke",
            gas.pressure_Pa, isentrope, "CoolProp's isentrope from (P0, T_w) at the gas's "
            "density there (Span et al. 2000)", ISENTROPE_TOLERANCE, unit="Pa")]
    q = gas.heat_to_wall_J / gas.mass_kg
    low, _ = isentrope_state(*start, entropy_drop_J_kg_K=q / gas.wall_temperature_K)
    high, _ = isentrope_state(*start, entropy_drop_J_kg_K=q / gas.temperature_max_K)
    note = (f"heat to the wall {gas.heat_to_wall_J:.4g} J, T_max {gas.temperature_max_K:.1f} K; "
            f"the isentrope would give {isentrope_state(*start)[0]:.6g} Pa")
    return [
        make_check(f"{_tag(landing)}.p_gas_second_law_low_Pa", "p_gas at the maximum stroke",
                   gas.pressure_Pa, low, "second law: CoolProp's p(rho, s0 - q / T_w)",
                   SECOND_LAW_TOLERANCE, "minimum", "Pa", note),
        make_check(f"{_tag(landing)}.p_gas_second_law_high_Pa", "p_gas at the maximum stroke",
                   gas.pressure_Pa, high, "second law: CoolProp's p(rho, s0 - q / T_max)",
                   SECOND_LAW_TOLERANCE, "bound", "Pa", note),
    ]


def _oil_checks(result: LadderResult) -> list[Check]:
    """With compressible oil every chamber starts at P0, and the lower chamber's pressure
    cannot rise faster than K A_eff v / V_2 (no oil enters it during the compression); with
    rigid oil the force is largest at touchdown."""
    out = []
    p0, area = result.initial_pressure_Pa, result.effective_area_m2
    for landing in result.landings:
        if landing.rung == "orifice":
            i = first_force_peak(landing)
            out.append(make_check(
                f"{_tag(landing)}.t_first_force_peak_s", "first force peak", landing.time_s[i],
                0.0, "rigid oil: the hydraulic force jumps to its peak at touchdown and falls "
                "as the buffer slows", 1e-12, "absolute", "s"))
        if landing.rung != "oil":
            continue
        out.append(make_check(
            f"{_tag(landing)}.touchdown_force_N", "force at touchdown", landing.force_N[0],
            p0 * area, "every chamber at the preload: F = P0 A_eff", TOUCHDOWN_TOLERANCE,
            unit="N"))
        i = first_force_peak(landing)
        volume = result.lower_volume_m3 - area * landing.stroke_m[i]
        speed = max(landing.velocity_m_s[:i + 1].max(), landing.v0_m_s)
        earliest = ((landing.p_lower_Pa[i] - p0) * volume
                    / (result.bulk_modulus_Pa * area * speed))
        out.append(make_check(
            f"{_tag(landing)}.t_first_force_peak_s", "first force peak", landing.time_s[i],
            earliest, "mass conservation: dp_2/dt <= K A_eff v_max / V_2, so the peak comes no "
            "earlier than (p_2 - P0) V_2 / (K A_eff v_max)", 0.0, "minimum", "s",
            f"the earliest {earliest * 1e3:.2f} ms"))
    return out


def _rigid_limit_checks(result: LadderResult) -> list[Check]:
    stiff, rigid = result.stiff_oil, result.landing("orifice", result.stiff_oil.v0_m_s)
    return [make_check(
        f"ladder.rigid_oil_limit.{metric}", metric, getattr(stiff.metrics, metric),
        getattr(rigid.metrics, metric), f"the rigid-oil rung (K -> inf): the compressible rung "
        f"at {STIFF_OIL_FACTOR:g} K without air", RIGID_LIMIT_TOLERANCE, unit=unit)
        for metric, unit in (("stroke_max_m", "m"), ("force_max_N", "N"),
                             ("p_lower_max_Pa", "Pa"), ("p_gas_max_Pa", "Pa"))]


def physical_fit_checks(result: PhysicalFitResult) -> tuple[Check, ...]:
    """The physical model against the paper's five 3 m/s targets (non-gating: what the orifice
    law cannot all meet is a limit of the model; the note gives the reason)."""
    reason = (f"the paper's stroke and force need an efficiency of at least "
              f"{result.efficiency_needed:.3f}; the physical model reaches "
              f"{result.physical.efficiency:.3f} (an orifice's force goes with v^2 and peaks "
              "at touchdown)")
    return tuple(make_check(
        f"physical_3ms_variable.{row.metric}", row.metric, row.physical_model, row.paper,
        f"paper, {row.where}", row.tolerance, unit=_unit(row.metric), gating=False, note=reason)
        for row in result.rows)


def _unit(metric: str) -> str:
    return metric.rsplit("_", 1)[-1] if metric.endswith(("_m", "_s", "_N", "_Pa")) else ""


def predictions_checks(result: PredictionsResult) -> tuple[Check, ...]:
    """Every bisection landing ran (gating), and the physical model's 5 m/s landing against
    the paper's about 100 MPa and 10 g (non-gating: the paper's two numbers disagree with each
    other, docs/model.md, section 5)."""
    failed = [f"{model} at {s.mass_kg:g} kg: {s.error}" for model, speeds in result.bottoming.items()
              for s in speeds if s.error]
    out = [make_check("predictions.bisection_failures", "landings that failed", len(failed), 0,
                      "every landing of the bisection runs (a failure is never a verdict)", 0,
                      "absolute", note="; ".join(failed))]
    metrics = result.landing_5ms[PHYSICAL]
    note = (f"bottomed out: {metrics.bottomed_out} (stroke {metrics.stroke_max_m:.4f} m); the "
            "paper's 100 MPa and 10 g disagree with each other")
    for metric, reported, unit in LIMITS_5MS:
        value, where = result.reported[reported]
        out.append(make_check(f"physical_5ms_variable.{metric}", metric,
                              getattr(metrics, metric), value, f"paper, {where}",
                              PAPER_5MS_TOLERANCE, unit=unit, note=note, gating=False))
    return tuple(out)
