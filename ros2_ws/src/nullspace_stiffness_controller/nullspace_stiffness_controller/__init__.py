"""Null-space stiffness controller: shapes the tool stiffness of a redundant arm through its self-motion (pure maths library + rclpy node)."""
