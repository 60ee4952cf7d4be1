"""Flow curves and the critical volume fraction of Section 3.1 (Fig. 5).

P* = P D_eqv / k_n against gamma-dot* = gamma-dot D_eqv / sqrt(k_n / (rho D_eqv)),
with D_eqv = sum_i N_i D_eqv^i over the mix (N_i number fractions, D_eqv^i
the diameter of the sphere of the rod's volume; `grains.molecule.equivalent_diameter`).

The criterion for phi_c: below jamming the assembly flows like a dense gas,
P* ~ gamma-dot*^2 (Bagnold), and P* vanishes as the shear rate goes to zero;
above it a yield stress remains, P* ~ gamma-dot*^0. So each phi is called
jammed when the log-log slope of its flow curve between its two lowest shear
rates is below 1, the midpoint of the two regimes. phi_c lies between the
densest unjammed phi below the loosest jammed one and that jammed phi; its
estimate is where the slope, linear between the two, crosses 1.
"""

import math

import numpy as np
import pandas as pd

# the slope between the inertial (2) and quasi-static (0) regimes
JAMMED_SLOPE = 1.0


def dimensionless_pressure(pressure: float, d_eqv: float, k_n: float) -> float:
    return pressure * d_eqv / k_n


def dimensionless_shear_rate(shear_rate: float, d_eqv: float, k_n: float, density: float) -> float:
    return shear_rate * d_eqv / math.sqrt(k_n / (density * d_eqv))


def low_rate_slopes(curves: pd.DataFrame) -> pd.Series:
    """d ln P* / d ln gamma-dot* between the two lowest shear rates of each phi
    (columns phi, shear_rate_star, pressure_star); NaN where a phi has fewer
    than two rates or a non-positive pressure."""

    def slope(group: pd.DataFrame) -> float:
        g = group.sort_values("shear_rate_star").head(2)
        if len(g) < 2 or (g["pressure_star"] <= 0).any():
            return math.nan
        x, y = np.log(g["shear_rate_star"].to_numpy()), np.log(g["pressure_star"].to_numpy())
        return float((y[1] - y[0]) / (x[1] - x[0]))

    return curves.groupby("phi")[["shear_rate_star", "pressure_star"]].apply(slope).sort_index()


def critical_volume_fraction(curves: pd.DataFrame) -> dict:
    """phi_c by the criterion of the module docstring: its estimate, the
    bracket [densest unjammed phi, loosest jammed phi] (None where the grid
    does not reach that side) and every phi's slope."""
    slopes = low_rate_slopes(curves).dropna()
    jammed = slopes[slopes < JAMMED_SLOPE]
    result = {
        "criterion": (
            "loosest phi whose flow curve rises with slope < 1 in log-log between its "
            "two lowest shear rates (P* no longer vanishing as the rate goes to zero), "
            "bracketed below by the densest phi under it with slope >= 1; "
            "phi_c interpolates the slope linearly to 1 between the two"
        ),
        "slopes": {f"{phi:g}": s for phi, s in slopes.items()},
        "phi_c": None,
        "bracket": [None, None],
        "monotonic": bool(np.all(np.diff(slopes.to_numpy()) <= 1e-9)),
    }
    if jammed.empty:
        result["bracket"] = [float(slopes.index.max()) if len(slopes) else None, None]
        return result
    phi_hi = float(jammed.index.min())
    below = slopes[slopes.index < phi_hi]
    if below.empty:
        result["bracket"] = [None, phi_hi]
        return result
    phi_lo = float(below.index.max())
    s_lo, s_hi = slopes[phi_lo], slopes[phi_hi]
    result["bracket"] = [phi_lo, phi_hi]
    result["phi_c"] = phi_lo + (s_lo - JAMMED_SLOPE) / (s_lo - s_hi) * (phi_hi - phi_lo)
    return result
