"""Polytropic nitrogen (eq. 8): the one copy of the gas law and its stored energy."""
from __future__ import annotations

import math


def polytropic_pressure(initial_pressure_Pa: float, initial_volume_m3: float, volume_m3: float,
                        polytropic_index: float) -> float:
    """Gas pressure P = P0 (V0 / V)^n (eq. 8), in Pa.

    Parameters
    ----------
    initial_pressure_Pa, initial_volume_m3 : float
        State at the start of the landing (Pa, m^3).
    volume_m3 : float
        Current gas volume in m^3 (positive).
    polytropic_index : float
        n, dimensionless.
    """
    return initial_pressure_Pa * (initial_volume_m3 / volume_m3) ** polytropic_index


def polytropic_energy(initial_pressure_Pa: float, initial_volume_m3: float, volume_m3: float,
                      polytropic_index: float) -> float:
    """Work done on the gas from V0 to V, -integral P dV = P0 V0 [(V0/V)^(n-1) - 1] / (n - 1), in J
    (P0 V0 ln(V0/V), its limit, for the isothermal n = 1)."""
    n = polytropic_index
    if n == 1.0:
        return initial_pressure_Pa * initial_volume_m3 * math.log(initial_volume_m3 / volume_m3)
    return (initial_pressure_Pa * initial_volume_m3 / (n - 1.0)
            * ((initial_volume_m3 / volume_m3) ** (n - 1.0) - 1.0))


def column_pressure(initial_pressure_Pa: float, column_length_m: float, stroke_m: float,
                    polytropic_index: float) -> float:
    """Pressure of a gas column of constant area compressed by ``stroke_m`` (eq. 8 with eq. 10's
    V_a = A_a (l_a0 - x)), in Pa."""
    return polytropic_pressure(initial_pressure_Pa, column_length_m,
                               column_length_m - stroke_m, polytropic_index)


def column_stroke(initial_pressure_Pa: float, column_length_m: float, pressure_Pa: float,
                  polytropic_index: float) -> float:
    """Stroke in m at which the column of :func:`column_pressure` reaches ``pressure_Pa``:
    x = l_a0 (1 - (P0 / P)^(1/n)) (eq. 8 inverted)."""
    return column_length_m * (1.0 - (initial_pressure_Pa / pressure_Pa)
                              ** (1.0 / polytropic_index))
