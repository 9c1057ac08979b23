# MotorState: the hybrid motor's state at the end of each step.
# Published by motor on /motor/state every step; consumed by oxidiser_feed (with
# feed_coupled, the N2O and helium the motor drew through the injector, which the feed
# removes from its tank; otherwise the chamber back-pressure for the feed's own injector),
# vehicle (thrust along body +x, motor propellant mass), the MAVLink bridge, the recorder and
# the summaries (hybrid_sitl.summary.propulsion).
# Version 2: total_impulse_ns renamed total_impulse_n_s (newton-seconds; _ns is nanoseconds);
# feed_coupled, oxidiser_drawn_kg and helium_drawn_kg added (the motor integrates the
# injector flow against its own chamber pressure); oxidiser_mass_flow_kg_s is the injector
# flow at the end of the step.
uint32 MESSAGE_VERSION=2
std_msgs/Header header
bool ignited                        # true once the grain has lit (or the curve started)
bool burning                        # true while the grain burns
bool igniter_burning                # true while the igniter is energised and not spent
bool burnt_through                  # true once the web is consumed (fuel flow ended)
bool thrust_curve_mode              # true: thrust from a curve file, chamber fields unused
bool feed_coupled                   # true: oxidiser_drawn_kg / helium_drawn_kg are what the feed removes
uint8 nozzle_regime                 # [1] nozzle flow regime (HRPC critical pressure ratios)
uint8 REGIME_NO_FLOW=0
uint8 REGIME_SUBSONIC=1
uint8 REGIME_SHOCK_IN_NOZZLE=2
uint8 REGIME_SUPERSONIC=3
float64 chamber_pressure_pa         # [Pa] stagnation pressure in the chamber
float64 chamber_temperature_k       # [K] flame temperature (table value)
float64 ambient_pressure_pa         # [Pa] ambient pressure at the nozzle exit
float64 exit_pressure_pa            # [Pa] nozzle exit-plane pressure
float64 exit_mach                   # [1] nozzle exit Mach number
float64 thrust_n                    # [N] thrust, along body +x (FLU)
float64 thrust_coefficient          # [1] CF = F / (pc At)
float64 total_impulse_n_s           # [N*s] impulse delivered since t = 0
float64 oxidiser_mass_flow_kg_s     # [kg/s] N2O flow through the injector at the end of the step
float64 fuel_mass_flow_kg_s         # [kg/s] fuel flow from the grain
float64 nozzle_mass_flow_kg_s       # [kg/s] gas flow out of the nozzle
float64 of_ratio                    # [1] oxidiser-to-fuel mass ratio of the chamber gas
float64 regression_rate_m_s         # [m/s] fuel regression rate
float64 port_diameter_m             # [m] diameter of each port
float64 grain_mass_kg               # [kg] fuel left in the grain (sliver included)
float64 propellant_mass_kg          # [kg] propellant the motor holds (grain; whole load in thrust-curve mode)
float64 fuel_burned_kg              # [kg] fuel consumed since t = 0
float64 oxidiser_burned_kg          # [kg] oxidiser that entered a burning chamber
float64 oxidiser_drawn_kg           # [kg] N2O drawn through the injector since t = 0 (lit or not)
float64 helium_drawn_kg             # [kg] helium drawn with it since t = 0 (vapour phase)
float64 c_star_m_s                  # [m/s] delivered characteristic velocity (efficiency applied)
float64 gamma                       # [1] specific-heat ratio of the chamber gas
float64 molar_mass_kg_mol           # [kg/mol] molar mass of the chamber gas
