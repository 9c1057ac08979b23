/**:
  ros__parameters:
    step_s: 0.005
    seed: 7
sim_clock:
  ros__parameters:
    t_end_s: 5.0
    end_on_events: [LANDED]
    stall_timeout_s: 5.0
toy_plant:
  ros__parameters:
    component_class: "toys:ToyPlant"
    noise: 0.3
toy_fc:
  ros__parameters:
    component_class: "toys:ToyFc"
    land_after_s: 1.0
