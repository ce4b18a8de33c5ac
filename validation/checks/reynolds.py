"""Reynolds validity as checks: is each passage laminar over the stroke, as eq. 7 assumes?"""
from __future__ import annotations

from validation.checks.record import Check, make_check, not_gating
from validation.studies.reynolds import ReynoldsResult

CFD_CHECK_LANDING = "variable_3ms"  # the landing of the paper's Sec. 4 Fluent check
REYNOLDS_SOURCE = ("laminar limit of a long round passage, Re < 2000 (docs/references.md; measured "
                   "struts run at 1e4-1e5, Walls, NACA TN 3426)")
ORIFICE_LAW_REASON = ("this model's passages follow the orifice law: the laminar "
                      "limit bounds the paper's Hagen-Poiseuille law (eq. 7), not the orifice "
                      "law with C_d(Re, L/d), which holds over all Re; the physical buffer's "
                      "maximum compression is checked against the CFD in section cfd54")


def checks(result: ReynoldsResult) -> tuple[Check, ...]:
    """:func:`reynolds_checks` of every passage and landing studied (none gating when the
    model's law is not the laminar one, ``result.laminar_law``)."""
    out = tuple(c for row in result.rows for c in reynolds_checks(row))
    if result.laminar_law:
        return out
    return tuple(not_gating(c, ORIFICE_LAW_REASON) for c in out)


def reynolds_checks(row: dict) -> list[Check]:
    """Two checks per passage and landing.

    ``reynolds_<landing>_<passage>`` (non-gating finding): the largest Re of the compression
    against the laminar limit. It states where eq. 7 does not hold; it is not a defect of the
    code, so it does not fail the run. ``reynolds_at_stroke_max_<landing>_<passage>`` (gating):
    Re at the maximum stroke: gating for the landing of the paper's 54 MPa check
    (CFD_CHECK_LANDING), where the laminar lumped model is compared with the CFD; a finding for
    the others.
    """
    tag = f"{row['landing']}_{row['passage']}"
    where = (f"laminar only after t = {row['laminar_after_t_s']:.5f} s (stroke "
             f"{row['laminar_after_stroke_m']:.4f} m) up to the maximum stroke at "
             f"t = {row['t_stroke_max_s']:.5f} s; laminar over "
             f"{100 * row['laminar_fraction_of_time']:.0f}% of the compression time")
    return [
        make_check(f"reynolds_{tag}", f"max Re, {row['passage']}, compression, {row['landing']}",
                   row["re_max"], row["limit"], REYNOLDS_SOURCE, 0.0, kind="bound",
                   note=f"peak at t = {row['t_re_max_s']:.4f} s; {where}", gating=False),
        make_check(f"reynolds_at_stroke_max_{tag}",
                   f"Re at maximum stroke, {row['passage']}, {row['landing']}",
                   row["re_at_stroke_max"], row["limit"], REYNOLDS_SOURCE, 0.0, kind="bound",
                   note=stroke_max_note(row), gating=row["landing"] == CFD_CHECK_LANDING),
    ]


def stroke_max_note(row: dict) -> str:
    """Why Re at the maximum stroke matters for this landing."""
    if row["landing"] == CFD_CHECK_LANDING:
        return ("the instant of the paper's 54 MPa check must be laminar for the "
                "Hagen-Poiseuille comparison with the CFD to mean anything; there v = 0, so "
                "the flows driven by the body vanish and only a spool still moving, or a stroke "
                "ending on its stop at speed, keeps Re up (the laminar window before it is in "
                "the section's text)")
    if row["bottomed_out"]:
        return "the landing bottoms out: the stroke ends on the stop at speed, not at rest"
    return "the spool valve still moves at the maximum stroke, driving flow through the holes"
