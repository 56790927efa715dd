"""ros2 launch robot_sim_bridge sim_bridge.launch.py [case:=1|2] [real_time_factor:=1.0] [gui:=false]

launch_ros form for a full ROS 2 install (launch_ros is not on PyPI, so it is not run here;
``run_sim_bridge.py`` in this folder does the same with ProcessGraph).
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _bridge(context):
    case = LaunchConfiguration("case").perform(context)
    name = "sia10f_planar.yaml" if case == "1" else "sia10f_planar_case2.yaml"
    config = os.path.join(get_package_share_directory("robot_sim_bridge"), "config", name)
    return [Node(package="robot_sim_bridge", executable="sim_bridge", name="sim_bridge",
                 output="screen",
                 parameters=[config, {
                     "real_time_factor": float(LaunchConfiguration("real_time_factor")
                                               .perform(context)),
                     "gui": LaunchConfiguration("gui").perform(context) == "true"}])]


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument("case", default_value="1", description="P1 CASE#1 or CASE#2 q_in"),
        DeclareLaunchArgument("real_time_factor", default_value="1.0"),
        DeclareLaunchArgument("gui", default_value="false"),
        OpaqueFunction(function=_bridge),
    ])
