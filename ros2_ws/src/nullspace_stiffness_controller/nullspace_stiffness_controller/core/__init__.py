"""Pure maths of null-space stiffness control (imports no rclpy). SI units throughout.

robot_model.py           RobotModel: URDF -> reduced Pinocchio model, FK, task J, dJ/dq, J+, P
jacobian_derivatives.py  closed-form dJ/dq of a revolute chain and its O(n) contractions
p1.py                    P1's planar set-up on the SIA10F, Table I, published CASE#1 numbers
stiffness.py             K_q = J^T K_xd J, paper and compliance K_x maps, ellipse, angle phi
objectives/              u(q) with analytic gradients: offdiag (P1 eq 9), stiffness_error (ours)
scaling.py, limits.py    P1's step scalings (11, 13); joint position/speed saturation
projector.py             NullspaceStep: dq = J+(dx + K_p e) + dq_N, dq_N = -alpha P grad u
simulate.py              run_p1: P1's offline simulation (scripts/reproduce_paper.py)
"""
