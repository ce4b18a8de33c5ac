"""The split of a flow between parallel passages with the orifice law: every passage of a group
at the same drop by its own forward law (lumped.passages, which the solver of the P2 -> Pn holes
never evaluates), the flows summing to the group's exactly, the creeping limit's conductance
split, and no silent failure."""
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lumped import load_buffer
from lumped.network import network
from lumped.passages import (annulus_pressure_drop_Pa, creeping_hole_coefficient,
                             orifice_pressure_drop_Pa)
from lumped.plant import build_plant
from lumped.split import (GapGeometry, HoleSet, SplitError, SplitMemory, inner_split,
                          monotone_root, spool_group_split)

RHO, MU = 890.0, 0.031
DAMPING = HoleSet(4.2e-3, 0.04, 12)
FLOW = HoleSet(1.6e-3, 0.04, 1)
SPOOL = HoleSet(4e-3, 0.03, 4)
VALVE = HoleSet(4e-3, 0.01, 1)
STATE = (0.1, 2.0, 0.0, 0.0)


def hole_drop(holes, q):
    return orifice_pressure_drop_Pa(q / holes.count, holes.diameter_m, holes.length_m, RHO, MU)


@pytest.mark.parametrize("q", [1e-9, 3e-7, 1e-5, 1e-3, 0.06, -0.02])
def test_the_holes_share_one_drop_and_carry_the_flow(q):
    split = inner_split(DAMPING, FLOW, q, RHO, MU, STATE, SplitMemory())
    assert split.q_inner_holes_m3_s + split.q_flow_hole_m3_s == pytest.approx(q, rel=1e-15)
    for holes, flow in ((DAMPING, split.q_inner_holes_m3_s), (FLOW, split.q_flow_hole_m3_s)):
        assert hole_drop(holes, flow) == pytest.approx(split.pressure_drop_Pa, rel=1e-11)


def creeping_conductance(holes):
    """Sampson + Poiseuille: dP = c mu V / (2 d), c = 12 pi + 64 L/d, V = Q / (n A)."""
    area = math.pi * holes.diameter_m**2 / 4
    c = creeping_hole_coefficient(holes.length_m / holes.diameter_m)
    return 2 * holes.diameter_m * holes.count * area / (c * MU)


def test_creeping_flow_splits_by_the_creeping_conductances():
    q = 1e-9   # hole Re ~ 1e-5
    split = inner_split(DAMPING, FLOW, q, RHO, MU, STATE, SplitMemory())
    g_d, g_f = creeping_conductance(DAMPING), creeping_conductance(FLOW)
    assert split.q_inner_holes_m3_s == pytest.approx(q * g_d / (g_d + g_f), rel=1e-12)
    assert split.pressure_drop_Pa == pytest.approx(q / (g_d + g_f), rel=1e-12)


@pytest.mark.parametrize("q, wall_speed", [(0.05, 0.0), (0.05, 0.8), (2e-4, -0.5),
                                           (-0.01, 0.0), (-1e-4, 0.3), (0.0, 0.4)])
@pytest.mark.parametrize("outer_radius", [0.06, 0.0405, 0.03975])
def test_the_spool_group_shares_one_drop(q, wall_speed, outer_radius):
    gap = GapGeometry(0.0395, outer_radius, 0.06, wall_speed)
    couette = math.pi * wall_speed * ((outer_radius**2 - 0.0395**2)
                                      / (2 * math.log(outer_radius / 0.0395)) - 0.0395**2)
    split = spool_group_split(SPOOL, VALVE, gap, q, couette, RHO, MU, STATE, SplitMemory())
    total = split.q_spool_holes_m3_s + split.q_annulus_m3_s + split.q_one_way_valve_m3_s
    assert total == pytest.approx(q, abs=1e-15)
    drop = split.pressure_drop_Pa
    scale = abs(drop) + 1e-9
    annulus = annulus_pressure_drop_Pa(split.q_annulus_m3_s, 0.0395, outer_radius, 0.06, RHO,
                                       MU, wall_speed)
    assert abs(annulus - drop) <= 1e-11 * scale
    assert abs(hole_drop(SPOOL, split.q_spool_holes_m3_s) - drop) <= 1e-9 * scale
    if drop < 0:   # the one-way valve opens when P1 > Pn
        assert abs(hole_drop(VALVE, split.q_one_way_valve_m3_s) - drop) <= 1e-9 * scale
    else:
        assert split.q_one_way_valve_m3_s == 0.0


def test_the_warm_start_changes_nothing_beyond_the_tolerance():
    cold = inner_split(DAMPING, FLOW, 0.03, RHO, MU, STATE, SplitMemory())
    memory = SplitMemory()
    inner_split(DAMPING, FLOW, 1e-6, RHO, MU, STATE, memory)   # a far state first
    warm = inner_split(DAMPING, FLOW, 0.03, RHO, MU, STATE, memory)
    assert warm.pressure_drop_Pa == pytest.approx(cold.pressure_drop_Pa, rel=1e-12)


def test_a_bracket_without_a_root_is_an_error_naming_the_group():
    with pytest.raises(SplitError, match="the test group.*holds no root"):
        monotone_root(lambda x: (x - 5.0, 1.0), 0.0, 1.0, 0.5, 1.0, lambda: "the test group")


def test_a_nan_state_is_an_error_not_a_nan():
    plant = build_plant(load_buffer().with_values({("passages", "law"): "orifice"}))
    with pytest.raises(SplitError, match=r"\[inner_holes\] \|\| \[flow_hole\] at x = 0.1 m"):
        network(plant, 0.1, float("nan"), 0.0, 0.0)


@settings(max_examples=60, deadline=None)
@given(root=st.floats(-1e3, 1e3), slope=st.floats(1e-3, 1e3), curvature=st.floats(0.0, 10.0))
def test_monotone_root_finds_the_root_of_an_increasing_function(root, slope, curvature):
    def residual(x):   # increasing: slope + curvature * |x - root| * 2 > 0
        d = x - root
        return slope * d + curvature * d * abs(d), slope + 2 * curvature * abs(d)
    x = monotone_root(residual, root - 2e3, root + 3e3, root + 1e3, 1e3, lambda: "test")
    assert abs(x - root) <= 1e-9



@pytest.mark.parametrize("root", [0.0, 0.5, -0.75])
def test_monotone_root_leaves_a_newton_cycle_for_bisection(root):
    """r = sign(x - c) sqrt|x - c| is increasing with its root at c, and Newton maps x to
    2c - x: from c + 1/4 (r = 1/2, slope 1, exact in floats) a two-cycle between c +- 1/4
    inside the bracket that never shrinks it (as Newton did across the one-way valve's
    opening, where the slope of its flow jumps). The safeguard must bisect and find c."""
    def residual(x):
        d = x - root
        return math.copysign(math.sqrt(abs(d)), d), 0.5 / math.sqrt(abs(d)) if d else math.inf
    x = monotone_root(residual, root - 1.0, root + 2.0, root + 0.25, 1.0, lambda: "test")
    assert abs(x - root) <= 1e-12
