"""ros2 launch stiffness_identification experiment.launch.py  (full ROS 2 installs only)

The node graph of scripts/run_experiment.py (kept in step with scripts/experiment/graph.py):
sim_bridge (P1's planar SIA10F, lock-stepped to the controller, /clock), nullspace_controller
(use_sim_time, K_xd = diag(1e5, 1e5) N/m), stiffness_identifier (use_sim_time) and bag_recorder
(all topics, MCAP in rosbag2's layout; `ros2 bag record -s mcap -a` works as well).
The protocol itself (identify, excitation, enable, identify) is driven by the script, or by hand:
  ros2 service call /enable std_srvs/srv/SetBool "{data: false}"
  ros2 service call /identify stiffness_msgs/srv/Identify "{include_zero: true}"
  ros2 service call /column/start std_srvs/srv/Trigger
  ros2 service call /enable std_srvs/srv/SetBool "{data: true}"
Arguments: case (1|2), objective (offdiag|stiffness_error), real_time_factor (1.0), gamma
(the controller's gradient gain; run_experiment.py computes a chatter-free one), bag (folder).
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node


def _cfg(package, name):
    return os.path.join(get_package_share_directory(package), "config", name)


def generate_launch_description():
    case = LaunchConfiguration("case")
    case2 = PythonExpression(["'", case, "' == '2'"])
    bridge_params = {"real_time_factor": LaunchConfiguration("real_time_factor"),
                     "lockstep": True, "publish_clock": True}
    bridge = [
        Node(package="robot_sim_bridge", executable="sim_bridge", name="sim_bridge",
             parameters=[_cfg("robot_sim_bridge", "sia10f_planar.yaml"), bridge_params],
             condition=UnlessCondition(case2), output="screen"),
        Node(package="robot_sim_bridge", executable="sim_bridge", name="sim_bridge",
             parameters=[_cfg("robot_sim_bridge", "sia10f_planar_case2.yaml"), bridge_params],
             condition=IfCondition(case2), output="screen"),
    ]
    return LaunchDescription([
        DeclareLaunchArgument("case", default_value="1"),
        DeclareLaunchArgument("objective", default_value="offdiag"),
        DeclareLaunchArgument("real_time_factor", default_value="1.0"),
        DeclareLaunchArgument("gamma", default_value="1.0e9"),
        DeclareLaunchArgument("bag", default_value="experiment_bag"),
        Node(package="stiffness_identification", executable="bag_recorder", name="bag_recorder",
             parameters=[{"output": LaunchConfiguration("bag")}], output="screen"),
        Node(package="nullspace_stiffness_controller", executable="nullspace_controller",
             name="nullspace_controller",
             parameters=[_cfg("nullspace_stiffness_controller", "sia10f_planar.yaml"),
                         {"use_sim_time": True, "objective": LaunchConfiguration("objective"),
                          "gamma": LaunchConfiguration("gamma")}], output="screen"),
        Node(package="stiffness_identification", executable="stiffness_identifier",
             name="stiffness_identifier",
             parameters=[_cfg("stiffness_identification", "identifier.yaml"),
                         {"use_sim_time": True, "settle_time": 0.4, "average_time": 0.3}],
             output="screen"),
        *bridge,
    ])
