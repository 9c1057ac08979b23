# FeedState: the oxidiser feed (N2O tank, helium supercharge, main valve, injector).
# Published by oxidiser_feed on /feed/state every step; consumed by motor (oxidiser flow into
# the chamber), vehicle (N2O and helium on board, liquid volume for the CG; the tank's
# position is the vehicle's parameter), the MAVLink bridge, the recorder and the summaries.
# Flows are averages over the step just ended (expelled mass / step), so they integrate to
# exactly the expelled totals below.
std_msgs/Header header
uint8 phase                         # [1] what the tank delivers
uint8 PHASE_LIQUID=1
uint8 PHASE_VAPOUR=2
uint8 PHASE_EMPTY=3
float64 tank_pressure_pa            # [Pa] tank (ullage) pressure, N2O vapour + helium
float64 tank_temperature_k          # [K] tank contents and wall temperature (equilibrium)
float64 vapour_pressure_pa          # [Pa] N2O saturation pressure at the tank temperature
float64 helium_partial_pressure_pa  # [Pa] helium partial pressure in the ullage
float64 oxidiser_mass_flow_kg_s     # [kg/s] N2O flow out of the tank into the chamber
float64 helium_mass_flow_kg_s       # [kg/s] helium flow into the chamber (vapour phase only)
float64 injector_upstream_pressure_pa  # [Pa] tank pressure minus the feed-line loss
float64 injector_pressure_drop_pa   # [Pa] injector upstream pressure minus chamber pressure
float64 chamber_pressure_pa         # [Pa] chamber pressure the injector saw this step
float64 valve_position              # [1] main valve, 0 closed .. 1 fully open
float64 valve_command               # [1] last commanded valve position
float64 liquid_mass_kg              # [kg] liquid N2O in the tank
float64 vapour_mass_kg              # [kg] N2O vapour in the tank
float64 helium_mass_kg              # [kg] helium in the tank
float64 liquid_density_kg_m3        # [kg/m^3] liquid N2O density
float64 ullage_density_kg_m3        # [kg/m^3] ullage gas density (N2O vapour + helium)
float64 liquid_volume_m3            # [m^3] volume of the liquid N2O
float64 tank_volume_m3              # [m^3] internal tank volume
float64 liquid_column_length_m      # [m] settled liquid column (tank length * volume fraction)
float64 n2o_loaded_kg               # [kg] N2O loaded at t = 0
float64 helium_loaded_kg            # [kg] helium loaded at t = 0
float64 n2o_expelled_kg             # [kg] N2O expelled since t = 0
float64 helium_expelled_kg          # [kg] helium expelled since t = 0
float64 burn_time_s                 # [s] time since the main valve first moved
