# Dispersions of the Stanford 3-inch N2O / 40 % Al-paraffin flight
# (params/stanford_3in_flight.yaml) for `hybrid-sitl montecarlo`.
#
#   ./hybrid-sitl montecarlo params/stanford_3in_flight.yaml \
#       --dispersions params/dispersions/stanford_3in.yaml --runs 200 --out reports/mc_stanford
#
# Each entry: a scenario parameter by its dotted path, a distribution (normal: mean
# defaults to the scenario's value; uniform: low/high; triangular: low/mode/high) and
# optional bounds that truncate it (they must contain its mean). The spreads are our
# estimates of what varies from one launch to the next, each with its reason; the paper
# (Stanford, the Stanford 3-inch rocket paper) gives none.
dispersions:
  # Load: 1.66 kg (Table 2), weighed on a field scale: +-30 g (1 sigma, ~2 %).
  oxidiser_feed.tank.n2o_mass_kg: {distribution: normal, std: 0.03, bounds: [1.55, 1.75]}
  # Fill temperature: 293.15 K assumed (Mojave, November); the bottle sits in the sun or
  # the shade: +-3 K (vapour pressure 45-56 bar). 303 K still holds 1.87 kg of liquid,
  # above the 1.75 kg bound (no overfilled sample).
  oxidiser_feed.tank.temperature_k: {distribution: normal, std: 3.0, bounds: [283.15, 303.15]}
  # Injector Cd 0.42 from one cold-flow test (IV.A): +-5 %.
  oxidiser_feed.injector.discharge_coefficient: {distribution: normal, std: 0.02,
                                                 bounds: [0.36, 0.48]}
  # Regression coefficient: 1.94e-4 is paraffin's 1.55e-4 raised by 25 % for aluminium
  # (section I), and the paper saw a still faster burn (IV.B): from plain paraffin to
  # +45 %, most likely at +25 %.
  motor.grain.regression_a: {distribution: triangular, low: 1.55e-4, mode: 1.94e-4,
                             high: 2.25e-4}
  # Drag factor beta "roughly equal to 2" (eq. 14, fitted to this flight): +-7.5 %.
  vehicle.aero.drag_multiplier: {distribution: normal, std: 0.15, bounds: [1.6, 2.4]}
  # Dry mass 8.15 kg from the Table 2 budget: +-1 % (as built against as weighed).
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 0.08}
  # Dry CG 1.49 m from the nose, placed from the budget: +-2 cm.
  vehicle.mass.dry_cg_from_nose_m: {distribution: normal, std: 0.02}
  # Launch stand: vertical by design (II.C), set up by eye: up to 2 deg off, any bearing.
  vehicle.rail.elevation_deg: {distribution: triangular, low: 88.0, mode: 90.0, high: 90.0}
  vehicle.rail.azimuth_deg: {distribution: uniform, low: 0.0, high: 360.0}
  # Gusts: calm to moderate turbulence about the mean wind.
  vehicle.wind.gust_intensity_m_s: {distribution: triangular, low: 0.0, mode: 0.5, high: 2.0}

# A per-run mean wind (not reported for the flight): a power-law profile with 3 +- 2 m/s at
# 10 m from any direction, the shear exponent of open desert ground (0.10-0.20, 1/7
# neutral), veering up to ~15 deg/km.
wind:
  altitude_m: [0, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 3000, 4000]
  reference_altitude_m: 10.0
  speed_m_s: {distribution: normal, mean: 3.0, std: 2.0, bounds: [0.0, 10.0]}
  direction_deg: {distribution: uniform, low: 0.0, high: 360.0}
  shear_exponent: {distribution: uniform, low: 0.10, high: 0.20}
  veer_deg_per_km: {distribution: normal, mean: 0.0, std: 15.0}
