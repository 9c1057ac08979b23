# RecoveryCommand: deploy a recovery stage.
# Published by the flight computer on /fc/recovery_cmd; consumed by vehicle. Idempotent:
# repeating a command for a stage already deployed changes nothing.
std_msgs/Header header
uint8 stage                 # [1] which parachute to deploy
uint8 DROGUE=1
uint8 MAIN=2
