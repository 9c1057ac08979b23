# Environment: the air around the vehicle and its aerodynamic and flight state (truth).
# Published by vehicle on /vehicle/environment every step (frame world); consumed by motor
# (ambient_pressure_pa for the nozzle), the MAVLink bridge, the recorder and the summaries.
# Heights refer to the vehicle's centre of gravity.
std_msgs/Header header
float64 altitude_agl_m              # [m] height above the launch pad (world z)
float64 altitude_asl_m              # [m] geometric altitude above mean sea level
float64 ambient_pressure_pa         # [Pa] static air pressure
float64 density_kg_m3               # [kg/m^3] air density
float64 temperature_k               # [K] static air temperature
float64 speed_of_sound_m_s          # [m/s] speed of sound in the ambient air
float64 gravity_m_s2                # [m/s^2] magnitude of gravity
float64 wind_east_m_s               # [m/s] wind (air velocity over the ground), east
float64 wind_north_m_s              # [m/s] wind, north
float64 wind_up_m_s                 # [m/s] wind, up
float64 airspeed_m_s                # [m/s] magnitude of the velocity relative to the air
float64 mach                        # [1] airspeed over speed of sound
float64 dynamic_pressure_pa         # [Pa] q = rho airspeed^2 / 2
float64 angle_of_attack_rad         # [rad] total angle between body x and the air velocity
float64 drag_coefficient            # [1] axial force coefficient in use (multiplier applied)
float64 cp_from_nose_m              # [m] centre of pressure aft of the nose tip
float64 cg_from_nose_m              # [m] centre of gravity aft of the nose tip
float64 static_margin_cal           # [1] (cp - cg) over the body diameter, calibres
float64 thrust_n                    # [N] main-motor thrust applied this step
float64 acceleration_east_m_s2      # [m/s^2] CG acceleration in the world, east
float64 acceleration_north_m_s2     # [m/s^2] CG acceleration, north
float64 acceleration_up_m_s2        # [m/s^2] CG acceleration, up
float64 distance_along_rail_m       # [m] CG travel along the launch rail
bool on_rail                        # true until the CG passes the rail's end
bool landed                         # true after ground contact (the flight is over)
bool drogue_deployed                # true once the drogue was commanded
bool main_deployed                  # true once the main parachute was commanded
float64 parachute_drag_area_m2      # [m^2] total Cd*S of the open canopies
