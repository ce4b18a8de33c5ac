"""The annular chamber's bore radius along the stroke as a monotone cubic spline.

``[annulus] taper_profile = "spline"`` puts a shape-preserving piecewise-cubic Hermite
interpolant (PCHIP; Fritsch & Carlson 1980, as scipy.interpolate.PchipInterpolator builds it)
through the knots (stroke, diameter): between knots that do not increase it does not increase
either, and it never leaves the knots' range. Knots on a straight line give that line (the
paper's linear taper, lumped.plant.bore_radius). Before the first knot and beyond the last the
bore is constant, as the linear taper is beyond taper_length_m.

The spline is held as plain floats (breakpoints and the cubic's coefficients per piece) so
that the right-hand side evaluates it without scipy.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator


@dataclass(frozen=True)
class BoreProfile:
    """A piecewise-cubic bore radius r_o(x) in m against the stroke x in m.

    Attributes
    ----------
    breakpoints_m : tuple of float
        Knot strokes x_0 < x_1 < ... in m.
    coefficients : tuple of (float, float, float, float)
        Per piece k, (c3, c2, c1, c0) of r_o = c3 s^3 + c2 s^2 + c1 s + c0 with s = x - x_k
        (m^-2, m^-1, 1, m).
    first_radius_m, last_radius_m : float
        r_o at the first and the last knot, m: the bore before and beyond them.
    """
    breakpoints_m: tuple[float, ...]
    coefficients: tuple[tuple[float, float, float, float], ...]
    first_radius_m: float
    last_radius_m: float

    def _piece(self, x: float) -> int | None:
        """The piece holding ``x`` (None outside [x_0, x_last))."""
        if not self.breakpoints_m[0] <= x < self.breakpoints_m[-1]:
            return None
        return bisect.bisect_right(self.breakpoints_m, x) - 1

    def radius_m(self, x: float) -> float:
        """r_o at stroke ``x`` (m), constant outside the knots, in m."""
        k = self._piece(x)
        if k is None:
            return self.first_radius_m if x < self.breakpoints_m[0] else self.last_radius_m
        c3, c2, c1, c0 = self.coefficients[k]
        s = x - self.breakpoints_m[k]
        return ((c3 * s + c2) * s + c1) * s + c0

    def slope(self, x: float) -> float:
        """dr_o/dx at ``x`` (dimensionless): the right-hand derivative, 0 outside the knots."""
        k = self._piece(x)
        if k is None:
            return 0.0
        return self._piece_slope(k, x)

    def continued_slope(self, x: float) -> float:
        """dr_o/dx at ``x`` (dimensionless) of the knots' cubics continued past their ends: the
        first piece's before the first knot, the last piece's beyond the last (the slope on
        the profile's side of an end, for a state a round-off past it)."""
        k = min(max(bisect.bisect_right(self.breakpoints_m, x) - 1, 0),
                len(self.coefficients) - 1)
        return self._piece_slope(k, x)

    def _piece_slope(self, k: int, x: float) -> float:
        c3, c2, c1, _ = self.coefficients[k]
        s = x - self.breakpoints_m[k]
        return (3.0 * c3 * s + 2.0 * c2) * s + c1


def spline_profile(knot_stroke_m, knot_diameter_m) -> BoreProfile:
    """The PCHIP bore profile through knots (stroke in m, diameter in m).

    Parameters
    ----------
    knot_stroke_m : sequence of float
        Increasing strokes of the knots, m (validated by lumped.parameters).
    knot_diameter_m : sequence of float
        The bore's diameter at each knot, m.

    Returns
    -------
    BoreProfile
        The radius r_o(x) = d(x) / 2.
    """
    strokes = np.asarray(knot_stroke_m, dtype=float)
    radii = np.asarray(knot_diameter_m, dtype=float) / 2.0
    poly = PchipInterpolator(strokes, radii, extrapolate=False)
    coefficients = tuple(tuple(float(c) for c in poly.c[:, k]) for k in range(poly.c.shape[1]))
    return BoreProfile(tuple(float(x) for x in poly.x), coefficients, float(radii[0]),
                       float(radii[-1]))
