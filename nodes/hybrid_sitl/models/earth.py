"""Earth constants, one name per meaning (SI).

- ``G0_M_S2``: standard gravity g0 = 9.80665 m/s^2 (3rd CGPM, 1901; the g0 of US76).
- ``US76_EARTH_RADIUS_M``: the effective Earth radius r0 = 6 356 766 m of the US Standard
  Atmosphere 1976 (NOAA-S/T 76-1562), the radius its geopotential altitude is defined with
  (eq. 18) and the plant's inverse-square gravity uses (``models.gravity``).
- ``MEAN_EARTH_RADIUS_M``: the IUGG mean Earth radius R1 = 6 371 008.8 m (GRS 80, Moritz
  1980), the flight computer's own gravity model (``models.estimator``): real avionics do
  not know the atmosphere model the plant flies in.
"""

from __future__ import annotations

__all__ = ["G0_M_S2", "MEAN_EARTH_RADIUS_M", "US76_EARTH_RADIUS_M"]

G0_M_S2 = 9.80665
US76_EARTH_RADIUS_M = 6_356_766.0
MEAN_EARTH_RADIUS_M = 6_371_008.8
