# FeedState: the oxidiser feed (N2O tank, helium supercharge, main valve, injector).
# Published by oxidiser_feed on /feed/state every step; consumed by motor (the outlet: flow
# law, injector and upstream state, valve; the motor integrates the injector flow against its
# own chamber pressure over its next step), vehicle (N2O and helium on board, liquid volume
# for the CG; the tank's position is the vehicle's parameter), the MAVLink bridge, the
# recorder and the summaries.
# Flows are averages over the step just ended (expelled mass / step), so they integrate to
# exactly the expelled totals below. With a coupled motor (MotorState feed_coupled) the feed
# removes what the motor reported drawing, one step after the motor drew it.
# Version 2: flow_law, injector_model, injector_cda_m2, ullage_gamma,
# outlet_n2o_mass_fraction, prescribed_mass_flow_kg_s, valve_opening_time_s and
# valve_closing_time_s added (the outlet as the motor integrates it); chamber_pressure_pa is
# the latest chamber pressure on /motor/state.
uint32 MESSAGE_VERSION=2
std_msgs/Header header
uint8 phase                         # [1] what the tank delivers
uint8 PHASE_LIQUID=1
uint8 PHASE_VAPOUR=2
uint8 PHASE_EMPTY=3
uint8 flow_law                      # [1] what the outlet passes over the next step
uint8 FLOW_NONE=0
uint8 FLOW_LIQUID_INJECTOR=1
uint8 FLOW_GAS_ORIFICE=2
uint8 FLOW_PRESCRIBED=3
uint8 injector_model                # [1] liquid injector model (FLOW_LIQUID_INJECTOR)
uint8 INJECTOR_SPI=0
uint8 INJECTOR_HEM=1
uint8 INJECTOR_DYER=2
float64 tank_pressure_pa            # [Pa] tank (ullage) pressure, N2O vapour + helium
float64 tank_temperature_k          # [K] tank contents and wall temperature (equilibrium)
float64 vapour_pressure_pa          # [Pa] N2O saturation pressure at the tank temperature
float64 helium_partial_pressure_pa  # [Pa] helium partial pressure in the ullage
float64 oxidiser_mass_flow_kg_s     # [kg/s] N2O flow out of the tank into the chamber
float64 helium_mass_flow_kg_s       # [kg/s] helium flow into the chamber (vapour phase only)
float64 injector_upstream_pressure_pa  # [Pa] tank pressure minus the feed-line loss
float64 injector_pressure_drop_pa   # [Pa] injector upstream pressure minus chamber pressure
float64 chamber_pressure_pa         # [Pa] chamber pressure on the latest /motor/state
float64 injector_cda_m2             # [m^2] discharge coefficient x orifice area, valve fully open
float64 ullage_gamma                # [1] ratio of specific heats of the ullage gas (gas orifice)
float64 outlet_n2o_mass_fraction    # [1] N2O share of what the outlet passes (1 with liquid)
float64 prescribed_mass_flow_kg_s   # [kg/s] flow at full valve opening (FLOW_PRESCRIBED)
float64 valve_position              # [1] main valve, 0 closed .. 1 fully open
float64 valve_command               # [1] last commanded valve position
float64 valve_opening_time_s        # [s] full stroke closed to open (constant slew rate)
float64 valve_closing_time_s        # [s] full stroke open to closed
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
