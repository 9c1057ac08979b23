# Dispersions of UKZN's Phoenix-1A with the PV-1 motor (params/phoenix_1a_flight.yaml) for
# `hybrid-sitl montecarlo`.
#
#   ./hybrid-sitl montecarlo params/phoenix_1a_flight.yaml \
#       --dispersions params/dispersions/phoenix_1a.yaml --runs 200 --out reports/mc_phoenix
#
# Format as params/dispersions/stanford_3in.yaml. The spreads are our estimates (HRPC,
# the HRPC motor-performance paper (2017), gives none), each with its
# reason.
dispersions:
  # Load: 20.8 kg (HRPC input i)) on a load cell: +-0.2 kg (1 %).
  oxidiser_feed.tank.n2o_mass_kg: {distribution: normal, std: 0.2, bounds: [20.0, 21.6]}
  # The scenario sets the fill by its pressure (65 bar with 22 g of helium), which fixes
  # the fill temperature (tank.temperature_k is replaced): a gauge read to +-1.5 bar.
  oxidiser_feed.fill_pressure_pa: {distribution: normal, std: 1.5e+5, bounds: [6.0e+6, 7.0e+6]}
  # Injector Cd 0.6 (HRPC input v), a hot-fire value): +-5 %.
  oxidiser_feed.injector.discharge_coefficient: {distribution: normal, std: 0.03,
                                                 bounds: [0.5, 0.7]}
  # Regression a = 0.155e-3 (HRPC input iv)): +-6 % between grains of one batch.
  motor.grain.regression_a: {distribution: normal, std: 1.0e-5, bounds: [1.3e-4, 1.8e-4]}
  # Combustion efficiency 0.9 (HRPC input vii)): +-2 points.
  motor.chamber.combustion_efficiency: {distribution: normal, std: 0.02, bounds: [0.84, 0.96]}
  # Drag: our component build-up table (the paper gives none): +-10 %.
  vehicle.aero.drag_multiplier: {distribution: normal, std: 0.1, bounds: [0.7, 1.3]}
  # Dry mass 67.8 kg and CG 2.75 m, both assumed from the 95 kg lift-off mass: +-1 %, +-5 cm.
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 0.7}
  vehicle.mass.dry_cg_from_nose_m: {distribution: normal, std: 0.05}
  # Rail 85 deg toward the east (sea): set to +-0.5 deg in elevation, +-2 deg in bearing.
  vehicle.rail.elevation_deg: {distribution: normal, std: 0.5, bounds: [83.5, 86.5]}
  vehicle.rail.azimuth_deg: {distribution: normal, std: 2.0, bounds: [84.0, 96.0]}
  vehicle.wind.gust_intensity_m_s: {distribution: triangular, low: 0.0, mode: 1.0, high: 3.0}

# A coastal range (Overberg): 5 +- 2.5 m/s at 10 m from any direction, shear exponent
# 0.10-0.16 (open sea to coast), veering up to ~10 deg/km.
wind:
  altitude_m: [0, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 4000, 6000]
  reference_altitude_m: 10.0
  speed_m_s: {distribution: normal, mean: 5.0, std: 2.5, bounds: [0.0, 15.0]}
  direction_deg: {distribution: uniform, low: 0.0, high: 360.0}
  shear_exponent: {distribution: uniform, low: 0.10, high: 0.16}
  veer_deg_per_km: {distribution: normal, mean: 0.0, std: 10.0}
