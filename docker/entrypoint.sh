#!/usr/bin/env bash
# Sources ROS 2 Jazzy and the workspace, then runs the command (default: the test suite).
set -e
source /opt/ros/jazzy/setup.bash
source /work/nullspace_stiffness/ros2_ws/install/setup.bash
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
exec "$@"
