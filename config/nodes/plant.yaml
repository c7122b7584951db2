# ROS 2 parameters of the plant node (heli_plant_node), a node-name block as `ros2 run` reads it:
#   heli_plant_node --ros-args --params-file config/nodes/plant.yaml -p mode:=realtime
# An unknown parameter or a value of the wrong type stops start-up with a message naming it.
heli_plant:
  ros__parameters:
    scenario: example1        # scenario name (config/scenarios/NAME.yaml) or a path to a YAML file
    mode: lockstep            # lockstep (each tick waits for its command) | realtime (wall timer)
    rate: 1.0                 # realtime: ticks at 27 Hz x rate
    duration: 0.0             # simulated seconds; 0 = the scenario's duration
    seed: -1                  # noise seed; -1 = the scenario's
    wait_for_peers: true      # tick 0 waits until the MPC and reference nodes subscribe
    recording: false          # also wait for a recorder (the launcher sets this)
    startup_timeout_s: 60.0   # give up when the peers have not come by then
    command_timeout_s: 10.0   # lockstep: give up when the command for t_k does not come
    max_speed: 0.0            # lockstep: at most N x real time (0 = as fast as the stack goes)
    stats_file: ""            # write a JSON run summary (ticks, missed deadlines, latency) here
    diagnostics_every: 27     # /diagnostics every N ticks (27 = once per simulated second; 0 = never)
