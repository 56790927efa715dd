# State of the null-space stiffness controller, published at state_rate (SI units).

# Stamp of the control cycle this state describes; frame_id is the task frame (base_link).
std_msgs/Header header

# Status codes.
uint8 STATUS_OK = 0           # running: primary task held, null-space motion active
uint8 STATUS_DISABLED = 1     # null-space motion switched off (enable service); command held or primary only
uint8 STATUS_WAITING = 2      # no joint_states received yet: nothing is commanded
uint8 STATUS_STALE = 3        # joint_states older than the watchdog limit or missing a joint: command held
uint8 STATUS_REJECTED = 4     # running, but the last input (K_xd, target) was rejected; see status_reason
uint8 STATUS_LIMIT = 5        # running, with a joint position or velocity limit active
uint8 STATUS_ERROR = 6        # internal error: command held; see status_reason

# Active joint names, in the order of every per-joint array below.
string[] joint_names
# Commanded joint positions q_cmd (rad), the nominal configuration integrated by the controller.
float64[] position_command
# Measured joint positions from joint_states (rad).
float64[] position_measured
# Tracking error q_cmd - q_measured (rad): the joint-spring deflection under load.
float64[] tracking_error
# Primary-task step dq_P of this cycle (rad).
float64[] primary_step
# Null-space step dq_N of this cycle (rad).
float64[] nullspace_step
# Step scaling alpha of dq_N = -alpha P grad(u) (unit: rad per unit of the gradient).
float64 alpha

# Name of the objective u(q) being minimised (offdiag, stiffness_error, ...).
string objective
# Objective value u(q_cmd) (unit depends on the objective; offdiag: N*m/rad, stiffness_error: 1).
float64 objective_value
# Norm of the objective gradient |grad u| (objective unit per rad).
float64 gradient_norm

# Tool position from the model at q_cmd (m, task axes) and its target x_d (m).
float64[] tcp_position
float64[] tcp_target

# Model tool stiffness K_x at q_cmd (compliance model (J K_q^-1 J^T)^-1 unless model says otherwise).
StiffnessMatrix stiffness_model
# Name of the model used for stiffness_model: compliance or paper (P1 eq. 8).
string stiffness_model_name
# Desired tool stiffness K_xd currently in effect (after blending), and the raw target.
StiffnessMatrix stiffness_desired
StiffnessMatrix stiffness_target

# Compute time of the last control cycle (s).
float64 cycle_time
# Achieved loop rate over the last second (Hz).
float64 loop_rate

uint8 status
# Human-readable reason for the status (empty when OK).
string status_reason
