# The node graph in two containers on one DDS domain:
#   sim:        robot_sim_bridge (PyBullet SIA10F, P1's planar set-up)
#   controller: nullspace_stiffness_controller + stiffness_identification
# Both use the host network namespace with discovery limited to the host (LOCALHOST) and the same
# ROS_DOMAIN_ID, so DDS traffic stays on the host's loopback. NOT run on the development machines.
#   docker compose -f docker/compose.yaml up --build
name: nullspace-stiffness
x-ros: &ros
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: nullspace-stiffness:latest
  network_mode: host
  ipc: host   # Fast DDS shared-memory transport between the two containers
  environment:
    ROS_DOMAIN_ID: "42"
    ROS_AUTOMATIC_DISCOVERY_RANGE: LOCALHOST

services:
  sim:
    <<: *ros
    command: >
      ros2 run robot_sim_bridge sim_bridge --ros-args
      --params-file /work/nullspace_stiffness/ros2_ws/install/robot_sim_bridge/share/robot_sim_bridge/config/sia10f_planar.yaml
  controller:
    <<: *ros
    depends_on: [sim]
    command: >
      bash -c "ros2 run stiffness_identification stiffness_identifier &
      exec ros2 run nullspace_stiffness_controller nullspace_controller --ros-args
      --params-file /work/nullspace_stiffness/ros2_ws/install/nullspace_stiffness_controller/share/nullspace_stiffness_controller/config/sia10f_planar.yaml"
