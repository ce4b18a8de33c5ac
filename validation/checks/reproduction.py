"""The paper reproduction as checks: the model's landings against every reported result.

Rows whose reported value the paper's own data contradict are shown with ``gating=False`` and
the contradiction in their note (docs/model.md gives the numbers); they never drive a fit. The
paper's own efficiency bound (``paper_consistency.*``) is shown in the report's consistency
section.
"""
from __future__ import annotations

from lumped.metrics import efficiency_bound

from validation.checks.record import Check, make_check, not_gating
from validation.studies.reproduction import ReproductionResult

# (metric, relative tolerance or absolute for overload) of the 3 m/s variable landing
TOLERANCES_3MS = (
    ("stroke_max_m", 0.02, "relative", "m"),
    ("t_stroke_max_s", 0.05, "relative", "s"),
    ("stroke_static_m", 0.01, "relative", "m"),
    ("force_max_N", 0.03, "relative", "N"),
    ("force_static_N", 0.005, "relative", "N"),
    ("p_gas_max_Pa", 0.03, "relative", "Pa"),
    ("p_lower_max_Pa", 0.05, "relative", "Pa"),
    ("p_static_Pa", 0.01, "relative", "Pa"),
    ("overload_max_g", 0.2, "absolute", "g"),
)
SOURCE = "paper"
CONSISTENCY_PREFIX = "paper_consistency."
PAPER_MODEL_PREFIXES = ("paper_3ms_", "paper_5ms_", "fixed_")
"""Checks whose reference is the paper's laminar model: its reported landings, and its Table 2 /
Sec. 5 finding that the fixed damper's peak force is the higher."""
PHYSICAL_MODEL_REASON = (
    "this is a physical-model file and the reference is the paper's laminar model of rigid "
    "oil (its landings; for fixed_*: its Table 2 / Sec. 5 ordering, which the orifice law's "
    "force peak at touchdown, where both dampers have the d_7 bore, need not keep); the "
    "physical model against the paper's 3 m/s numbers is section physical_fit's")


def checks(result: ReproductionResult) -> tuple[Check, ...]:
    """Every comparison of the model with the paper (Sec. 3.3, Table 2, Sec. 5)."""
    landings, reported = result.landings, result.reported
    out = _checks_3ms(landings.variable_3ms.metrics, reported["landing_3ms_variable"])
    out += _checks_fixed(landings, reported)
    out += _checks_efficiency(landings, reported,
                              result.spec_reported_as("landing_3ms_variable").touchdown_speed_m_s)
    out += _checks_5ms(landings.variable_5ms.metrics, reported["landing_5ms_variable"])
    return tuple(out)


def paper_checks(result: ReproductionResult) -> tuple[Check, ...]:
    """The model against the paper (the paper's checks of itself left out); for a buffer of
    the physical model those whose reference is the paper's laminar model do not gate
    (:data:`PAPER_MODEL_PREFIXES`), the energy bound still does."""
    out = tuple(c for c in checks(result) if not c.name.startswith(CONSISTENCY_PREFIX))
    if not result.landings.variable_3ms.plant.is_physical:
        return out
    return tuple(not_gating(c, PHYSICAL_MODEL_REASON) if c.name.startswith(PAPER_MODEL_PREFIXES)
                 else c for c in out)


def consistency_checks(result: ReproductionResult) -> tuple[Check, ...]:
    """The paper's reported numbers against each other (``paper_consistency.*``)."""
    return tuple(c for c in checks(result) if c.name.startswith(CONSISTENCY_PREFIX))


def _checks_3ms(metrics, reported):
    out = []
    for metric, tolerance, kind, unit in TOLERANCES_3MS:
        value, where = reported[metric]
        out.append(make_check(f"paper_3ms_variable.{metric}", metric, getattr(metrics, metric),
                              value, f"{SOURCE}, {where}", tolerance, kind, unit))
    return out


def _checks_fixed(landings, reported):
    variable = landings.variable_3ms.metrics.force_max_N
    out = []
    for name, result in (("0p10", landings.fixed_0p10), ("0p12", landings.fixed_0p12)):
        value, where = reported[f"landing_3ms_fixed_{name}"]["force_max_N"]
        model = result.metrics.force_max_N
        out.append(make_check(
            f"paper_3ms_fixed_{name}.force_max_N", "force_max_N", model, value,
            f"{SOURCE}, {where}", 0.05, unit="N", gating=False,
            note="contradicted by the paper's own data: at touchdown the variable damper has the "
                 "fixed d = 0.12 m geometry, and Table 2's 1404.5 kN with 81.2 % efficiency needs "
                 "a 0.126 m stroke by energy conservation; no fixed chamber diameter of this "
                 "buffer comes near it (hpbuffer consistency, [fixed_damper_family]; "
                 "docs/model.md, 'Table 2')"))
        out.append(make_check(
            f"fixed_{name}_not_below_variable.force_max_N", "force_max_N", model, variable,
            "paper, Table 2 and Sec. 5: the fixed damper's maximum resistance is the higher",
            1e-9, "minimum", "N"))
    return out


def _checks_efficiency(landings, reported, v0: float):
    metrics = landings.variable_3ms.metrics
    value, where = reported["landing_3ms_variable"]["efficiency"]
    paper = reported["landing_3ms_variable"]
    plant = landings.variable_3ms.plant
    paper_bound = efficiency_bound(plant, v0, paper["stroke_max_m"][0], paper["force_max_N"][0])
    return [
        make_check("energy_bound.model_efficiency", "efficiency", metrics.efficiency,
                   metrics.efficiency_bound,
                   "energy conservation: (m v0^2/2 + m g s_max)/(F_max s_max) (docs/references.md)",
                   1e-3, "bound"),
        make_check("paper_3ms_variable.efficiency", "efficiency", metrics.efficiency, value,
                   f"{SOURCE}, {where}", 0.02, gating=False,
                   note=f"the paper's 82.95 % exceeds the bound {paper_bound:.4f} that its own "
                        "F_max = 1094 kN and s_max = 0.203 m set"),
        make_check("paper_consistency.efficiency_bound", "efficiency_bound", paper_bound,
                   0.73, "developers' guide: (1/2 m v0^2 + m g s_max)/(F_max s_max) is about 0.73",
                   0.01, note=f"reported efficiency {value:.4f} > bound {paper_bound:.4f}: "
                              "the paper's efficiency is not reproducible by any energy-conserving "
                              "model"),
    ]


def _checks_5ms(metrics, reported):
    note = (f"stroke {metrics.stroke_max_m:.4f} m, bottomed out: {metrics.bottomed_out}; "
            "a laminar resistance fitted at 3 m/s dissipates too little at 5 m/s "
            "(docs/model.md, '5 m/s')")
    p_value, p_where = reported["p_oil_max_Pa"]
    g_value, g_where = reported["overload_max_g"]
    return [
        make_check("paper_5ms_variable.p_oil_max_Pa", "p_lower_max_Pa", metrics.p_lower_max_Pa,
                   p_value, f"{SOURCE}, {p_where}", 0.20, unit="Pa", note=note, gating=False),
        make_check("paper_5ms_variable.overload_max_g", "overload_max_g",
                   metrics.overload_max_g, g_value, f"{SOURCE}, {g_where}", 0.20, unit="g",
                   note=note, gating=False),
    ]
