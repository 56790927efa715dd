"""ros2 launch nullspace_stiffness_controller planar_sim.launch.py  (full ROS 2 installs only)

P1's planar set-up: the PyBullet bridge (robot_sim_bridge, config/sia10f_planar.yaml) and the
null-space stiffness controller (this package's config/sia10f_planar.yaml). Arguments:
  real_time_factor (default 1.0; 0 = as fast as possible), lockstep (default false),
  use_sim_time (default false; set true with lockstep / real_time_factor != 1).
Where launch_ros is not installable (the PyPI-only machines), use planar_sim.py in this folder:
it starts the same two processes through process_graph.
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    bridge_cfg = os.path.join(get_package_share_directory("robot_sim_bridge"), "config",
                              "sia10f_planar.yaml")
    ctl_cfg = os.path.join(get_package_share_directory("nullspace_stiffness_controller"),
                           "config", "sia10f_planar.yaml")
    rtf = LaunchConfiguration("real_time_factor")
    lockstep = LaunchConfiguration("lockstep")
    sim_time = LaunchConfiguration("use_sim_time")
    return LaunchDescription([
        DeclareLaunchArgument("real_time_factor", default_value="1.0"),
        DeclareLaunchArgument("lockstep", default_value="false"),
        DeclareLaunchArgument("use_sim_time", default_value="false"),
        Node(package="robot_sim_bridge", executable="sim_bridge", name="sim_bridge",
             parameters=[bridge_cfg, {"real_time_factor": rtf, "lockstep": lockstep}],
             output="screen"),
        Node(package="nullspace_stiffness_controller", executable="nullspace_controller",
             name="nullspace_controller",
             parameters=[ctl_cfg, {"use_sim_time": sim_time}], output="screen"),
    ])
