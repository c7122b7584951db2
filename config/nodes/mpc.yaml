# ROS 2 parameters of the MPC node (heli_mpc_node).
#   heli_mpc_node --ros-args --params-file config/nodes/mpc.yaml -p "Q:=[1.0, 2.0, 1.0]"
# The MPC weights and limits are ROS parameters that start at the scenario's values and can be
# changed while running (ros2 param set /heli_mpc Q "[1.0, 2.0, 1.0]"); an invalid change is
# refused with its reason, a valid one applies from the next step. Names (MPCSettings fields):
#   Q (3), R (4), euler_min (3), euler_max (3), rate_max (3), input_min (4), input_max (4),
#   increment_max (4), slack_linear, slack_quadratic
# They are deliberately not set here, so each scenario's own values apply.
heli_mpc:
  ros__parameters:
    use_sim_time: true        # the node's clock follows the plant's /clock
    scenario: example1        # scenario name or YAML path (the same as the plant's)
    wait_for_peers: true      # hold commands until the plant subscribes to them
    recording: false          # also wait for a recorder (the launcher sets this)
    reference_wait_s: 1.0     # wall seconds to wait for the reference of a measurement's stamp
    diagnostics_every: 1      # /diagnostics every N steps (0 = never)
