# Source this file (do not execute it): `source scripts/env.sh`.
# Activates the project's ROS 2 Jazzy environment (a sourced /opt/ros/jazzy or the .venv made by
# scripts/setup.sh), sources the colcon workspace overlay, and keeps DDS on loopback.
_NSC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
export NSC_ROOT="$_NSC_ROOT"
if [ -f /opt/ros/jazzy/setup.bash ] && [ "${NSC_USE_VENV:-0}" != "1" ]; then
  # shellcheck disable=SC1091
  source /opt/ros/jazzy/setup.bash
elif [ -f "$_NSC_ROOT/.venv/bin/activate" ]; then
  # shellcheck disable=SC1091
  source "$_NSC_ROOT/.venv/bin/activate"
  export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
else
  echo "env.sh: no ROS 2 found: run scripts/setup.sh first" >&2
fi
if [ -f "$_NSC_ROOT/ros2_ws/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_NSC_ROOT/ros2_ws/install/setup.bash"
fi
# DDS discovery never leaves the machine; every process uses loopback only.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
export RCUTILS_COLORIZED_OUTPUT="${RCUTILS_COLORIZED_OUTPUT:-0}"
unset _NSC_ROOT
