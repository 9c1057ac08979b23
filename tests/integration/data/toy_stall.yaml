/**:
  ros__parameters:
    step_s: 0.005
    seed: 7
sim_clock:
  ros__parameters:
    t_end_s: 60.0
    stall_timeout_s: 2.0
toy_plant:
  ros__parameters:
    component_class: "toys:ToyPlant"
    stall_at_step: 100
toy_fc:
  ros__parameters:
    component_class: "toys:ToyFc"
    land_after_s: 1000.0
