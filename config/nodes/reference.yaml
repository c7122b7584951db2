# ROS 2 parameters of the reference node (heli_reference_node): answers each measurement stamp
# t_k with r(t_k) of the scenario's piecewise-constant reference, stamped t_k.
#   heli_reference_node --ros-args --params-file config/nodes/reference.yaml -p scenario:=example2
heli_reference:
  ros__parameters:
    use_sim_time: true        # the node's clock follows the plant's /clock
    scenario: example1        # scenario name or YAML path (the same as the plant's)
    wait_for_peers: true      # hold answers until the MPC node subscribes
    recording: false          # also wait for a recorder (the launcher sets this)
    diagnostics_every: 27     # /diagnostics every N answers (27 = once per simulated second)
