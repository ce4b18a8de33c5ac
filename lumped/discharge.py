"""Table-valued corrections of the physical model's passage laws (a calibration by regime).

A calibration of the physical model (``hpbuffer calibrate --model physical``) gives, per hole
set, C_d at a few hole Reynolds numbers (CFD, or the correlation where no CFD reaches), and for
the annulus a multiplier of its wall-friction drop at a few gap Reynolds numbers. The law keeps
its shape and its continuity: what is interpolated is the logarithm of the table's ratio to the
law's own value, y(ln Re) = ln(C_d,table / C_d,law) (or ln F of the annulus), by a monotone
cubic Hermite interpolant in ln Re (Fritsch & Carlson 1980) with zero slopes at the table's ends
and held constant beyond them. y has a continuous first derivative, so the calibrated dP(Q)
keeps a continuous slope; :func:`hole_correction` and :func:`friction_correction` refuse a table
under which dP(Q) would not be strictly increasing.

C_d,law over all Reynolds numbers is Re / sqrt(Phi(Re)) of
:func:`lumped.passages.orifice_pressure_function` (the Lichtarowicz et al. correlation at
Re >= 10, the creeping law at Re <= 1, the blend between), so the calibrated hole law is
Phi_cal(Re) = Phi(Re) exp(-2 y(ln Re)).
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

from lumped.errors import ParameterError
from lumped.passages import (annulus_flow_area_m2, annulus_friction_drop_kernel,
                             annulus_pressure_drop_parts_kernel, couette_flow_rate_kernel,
                             law_discharge_coefficient, orifice_flow_rate_kernel,
                             orifice_pressure_drop_kernel, orifice_pressure_function)

MONOTONE_SAMPLES_PER_INTERVAL = 40
"""Points per table interval at which the calibrated law's monotonicity is checked."""


@dataclass(frozen=True)
class PassageTable:
    """One passage's table as a calibration file gives it: Reynolds numbers (increasing, > 0)
    and values (C_d of a hole set, or the annulus' friction multiplier F), dimensionless."""
    passage: str
    reynolds: tuple[float, ...]
    values: tuple[float, ...]


@dataclass(frozen=True)
class LogCorrection:
    """y(x), x = ln Re: cubic Hermite through (x_k, y_k) with slopes m_k, constant outside."""
    x: tuple[float, ...]
    y: tuple[float, ...]
    m: tuple[float, ...]

    def log_ratio(self, log_reynolds: float) -> tuple[float, float]:
        """(y, dy/dx) at x = ``log_reynolds`` (y held at the end values beyond the table)."""
        x = self.x
        if log_reynolds <= x[0]:
            return self.y[0], 0.0
        if log_reynolds >= x[-1]:
            return self.y[-1], 0.0
        k = bisect.bisect_right(x, log_reynolds) - 1
        h = x[k + 1] - x[k]
        t = (log_reynolds - x[k]) / h
        y0, y1, m0, m1 = self.y[k], self.y[k + 1], self.m[k] * h, self.m[k + 1] * h
        t2, t3 = t * t, t * t * t
        value = ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0
                 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * m1)
        slope = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * m0
                 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * m1) / h
        return value, slope

    def bounds(self) -> tuple[float, float]:
        """(min, max) of y over the whole line (a monotone interpolant stays within the data)."""
        return min(self.y), max(self.y)


def monotone_slopes(x: tuple[float, ...], y: tuple[float, ...]) -> tuple[float, ...]:
    """Fritsch-Carlson slopes of a monotone cubic Hermite interpolant (the harmonic mean of the
    neighbouring secants where they have one sign, 0 where they do not), 0 at both ends."""
    secants = [(y[k + 1] - y[k]) / (x[k + 1] - x[k]) for k in range(len(x) - 1)]
    slopes = [0.0] * len(x)
    for k in range(1, len(x) - 1):
        a, b = secants[k - 1], secants[k]
        if a * b > 0.0:
            w1 = 2 * (x[k + 1] - x[k]) + (x[k] - x[k - 1])
            w2 = (x[k + 1] - x[k]) + 2 * (x[k] - x[k - 1])
            slopes[k] = (w1 + w2) / (w1 / a + w2 / b)
    return tuple(slopes)


def log_correction(table: PassageTable, law_values: tuple[float, ...], what: str) -> LogCorrection:
    """The interpolant of ln(table value / law value) against ln Re (``what`` names it)."""
    re, values = table.reynolds, table.values
    if len(re) < 1 or len(re) != len(values):
        raise ParameterError(f"{what}: a table needs as many values as Reynolds numbers "
                             f"(at least one), got {len(re)} and {len(values)}")
    if not all(math.isfinite(r) and r > 0 for r in re) or any(
            b <= a for a, b in zip(re, re[1:])):
        raise ParameterError(f"{what}: reynolds must be positive and increasing, got {list(re)}")
    if not all(math.isfinite(v) and v > 0 for v in values):
        raise ParameterError(f"{what}: values must be positive numbers, got {list(values)}")
    x = tuple(math.log(r) for r in re)
    y = tuple(math.log(v / law) for v, law in zip(values, law_values))
    return LogCorrection(x, y, monotone_slopes(x, y))


def _check_increasing(correction: LogCorrection, exponent, what: str) -> None:
    """Raise unless ``exponent(Re, y'(ln Re))`` > 0 on the table: the calibrated drop's local
    exponent d ln dP / d ln Q (outside the table it is the law's own, positive)."""
    x = correction.x
    for k in range(len(x) - 1):
        for j in range(MONOTONE_SAMPLES_PER_INTERVAL + 1):
            u = x[k] + (x[k + 1] - x[k]) * j / MONOTONE_SAMPLES_PER_INTERVAL
            if exponent(math.exp(u), correction.log_ratio(u)[1]) <= 0.0:
                raise ParameterError(f"{what}: the table makes the pressure drop fall with the "
                                     f"flow near Re = {math.exp(u):.4g} (its values change too "
                                     "steeply); check the table")


def hole_correction(table: PassageTable, length_over_diameter: float) -> LogCorrection:
    """The C_d correction of one hole set of L/d ``length_over_diameter``: y = ln(C_d,table /
    C_d,law) interpolated in ln Re (module docstring); ParameterError naming the passage if the
    table is malformed or would make dP(Q) non-increasing."""
    what = f"calibration table [discharge.{table.passage}]"
    law = tuple(law_discharge_coefficient(r, length_over_diameter) for r in table.reynolds)
    correction = log_correction(table, law, what)

    def exponent(re, dy):   # Phi_cal = Phi exp(-2 y)
        phi, slope = orifice_pressure_function(re, length_over_diameter)
        return re * slope / phi - 2.0 * dy
    _check_increasing(correction, exponent, what)
    return correction


def friction_correction(table: PassageTable) -> LogCorrection:
    """The annulus' wall-friction multiplier F: y = ln F interpolated in ln Re of the gap's
    pressure-driven flow. dP_f grows at least linearly with the flow (exponent >= 1), so F dP_f
    increases wherever 1 + y' > 0 (checked)."""
    what = f"calibration table [discharge.{table.passage}]"
    correction = log_correction(table, (1.0,) * len(table.values), what)
    _check_increasing(correction, lambda re, dy: 1.0 + dy, what)
    return correction


# The calibrated laws, built on the laws' own kernels (lumped.passages keeps one copy of each
# formula, and its kernels stay as lumped.compiled compiles them).
INVERSE_TOLERANCE = 1e-14      # Newton in ln Q: stop once a step is below this
INVERSE_MAX_ITERATIONS = 60


def corrected_hole_drop(q: float, d: float, length: float, rho: float, mu: float,
                        correction: LogCorrection) -> tuple[float, float]:
    """(dP in Pa, d(dP)/dQ in Pa s m^-3) of one hole at the flow ``q`` (m^3/s) under a C_d
    correction: the law's dP times w = exp(-2 y(ln Re)) (C_d,cal = C_d,law e^y), so
    d(dP)/dQ = w (dP_law' - 2 dP_law y' / Q) (unchecked)."""
    drop, slope = orifice_pressure_drop_kernel(q, d, length, rho, mu)
    if q == 0.0:
        return 0.0, math.exp(-2.0 * correction.log_ratio(-math.inf)[0]) * slope
    reynolds = 4.0 * rho * abs(q) / (math.pi * mu * d)
    y, dy = correction.log_ratio(math.log(reynolds))
    weight = math.exp(-2.0 * y)
    return weight * drop, weight * (slope - 2.0 * abs(drop) * dy / abs(q))


def corrected_hole_flow(dp: float, d: float, length: float, rho: float, mu: float,
                        correction: LogCorrection) -> tuple[float, float]:
    """The inverse of :func:`corrected_hole_drop`: (Q in m^3/s, dQ/d(dP)) at the signed drop
    ``dp`` (Pa). Newton in u = ln |Q| on ln dP_cal(Q) - ln |dp|, bracketed by the law's own
    inverse at |dp| exp(2 y_min) and |dp| exp(2 y_max) (the interpolant stays within its
    data), bisection when a step leaves the bracket (unchecked)."""
    if dp == 0.0:
        return 0.0, 1.0 / corrected_hole_drop(0.0, d, length, rho, mu, correction)[1]
    target = abs(dp)
    y_min, y_max = correction.bounds()
    lo = math.log(orifice_flow_rate_kernel(target * math.exp(2.0 * y_min), d, length, rho, mu)[0])
    hi = math.log(orifice_flow_rate_kernel(target * math.exp(2.0 * y_max), d, length, rho, mu)[0])
    u = math.log(orifice_flow_rate_kernel(target, d, length, rho, mu)[0])
    u = min(max(u, lo), hi)
    log_target = math.log(target)
    for _ in range(INVERSE_MAX_ITERATIONS):
        q = math.exp(u)
        drop, slope = corrected_hole_drop(q, d, length, rho, mu, correction)
        g = math.log(drop) - log_target
        lo, hi = (u, hi) if g < 0.0 else (lo, u)
        step = g / (q * slope / drop)
        if abs(step) <= INVERSE_TOLERANCE * max(1.0, abs(u)):
            q = math.exp(u - step)
            return math.copysign(q, dp), 1.0 / slope
        u = u - step if lo < u - step < hi else 0.5 * (lo + hi)
    raise ParameterError(f"calibrated orifice law: no inverse at dP={dp!r} Pa (d={d!r} m)")


def corrected_gap_parts(q: float, r_i: float, r_o: float, length: float, rho: float, mu: float,
                        u: float, correction: LogCorrection) -> tuple[float, float, float]:
    """(dP, d(dP)/dQ, friction part) of the annulus (lumped.passages.
    annulus_pressure_drop_parts_kernel) with its friction part times F = exp(y(ln Re_p)), Re_p
    = rho |Q_p| D_h / (A mu) of the pressure-driven flow Q_p = Q - Q_U (unchecked, SI)."""
    drop, slope, friction = annulus_pressure_drop_parts_kernel(q, r_i, r_o, length, rho, mu, u)
    friction_slope = annulus_friction_drop_kernel(q, r_i, r_o, length, rho, mu, u)[1]
    driven = abs(q - couette_flow_rate_kernel(r_i, r_o, u))
    if driven == 0.0:
        factor = math.exp(correction.log_ratio(-math.inf)[0])
        return drop, slope + (factor - 1.0) * friction_slope, 0.0
    reynolds = rho * driven * 2.0 * (r_o - r_i) / (annulus_flow_area_m2(r_i, r_o) * mu)
    y, dy = correction.log_ratio(math.log(reynolds))
    factor = math.exp(y)
    new_slope = factor * (friction_slope + abs(friction) * dy / driven)
    return drop + (factor - 1.0) * friction, slope - friction_slope + new_slope, factor * friction
