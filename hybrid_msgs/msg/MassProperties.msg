# MassProperties: the vehicle's mass, centre of gravity and inertia (truth).
# Published by vehicle on /vehicle/mass every step (frame base_link, FLU: x out of the
# nose); computed from /feed/state (oxidiser, helium) and /motor/state (grain); consumed
# by the MAVLink bridge, the recorder and ACS tuning tools.
std_msgs/Header header
float64 mass_kg                     # [kg] total mass
float64 propellant_mass_kg          # [kg] oxidiser, pressurant and fuel on board
float64 oxidiser_mass_kg            # [kg] liquid plus vapour oxidiser in the tank
float64 fuel_mass_kg                # [kg] fuel grain remaining
float64 cg_from_nose_m              # [m] centre of gravity aft of the nose tip (on the axis)
float64 ixx_kg_m2                   # [kg*m^2] roll inertia about the CG
float64 iyy_kg_m2                   # [kg*m^2] pitch inertia about the CG
float64 izz_kg_m2                   # [kg*m^2] yaw inertia about the CG
float64 ixy_kg_m2                   # [kg*m^2] tensor entry xy about the CG
float64 ixz_kg_m2                   # [kg*m^2] tensor entry xz about the CG
float64 iyz_kg_m2                   # [kg*m^2] tensor entry yz about the CG
float64 liquid_column_length_m      # [m] length of the settled liquid oxidiser column
