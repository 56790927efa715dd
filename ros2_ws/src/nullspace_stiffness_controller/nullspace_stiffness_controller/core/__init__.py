"""Pure maths of null-space stiffness control (imports no rclpy): kinematics, stiffness maps,
objectives, the null-space step and P1's offline reproduction. SI units throughout."""
