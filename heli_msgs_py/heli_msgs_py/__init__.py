"""Message conventions of the helicopter MPC stack, and its run tooling (launcher, recorder, MCAP).

The conversion modules import ROS message types; :mod:`heli_msgs_py.ros_env` and the command line
do not, so the pure cores and the CLI stay importable without a ROS installation.
"""
