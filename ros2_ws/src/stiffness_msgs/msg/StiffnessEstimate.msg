# A tool stiffness identified from measured displacement under known force (SI units).

std_msgs/Header header

# Identification method: static_lsq, wavelet_column, online_rls.
string method
# False if the estimate was refused; reason says why (saturated sensor, force too small,
# excitations not independent, stale input, ...). A refused estimate leaves stiffness empty.
bool valid
string reason

# Estimated stiffness K_x (N/m for translations) and its inverse, the compliance C_x (m/N).
StiffnessMatrix stiffness
StiffnessMatrix compliance

# Eigenvalues of K_x, ascending (N/m), and eigenvectors, row-major m x m with one
# eigenvector per COLUMN (unitless): the stiffness ellipse.
float64[] eigenvalues
float64[] eigenvectors
# Principal-axis angle theta of the ellipse: angle between the eigenvector of the largest
# eigenvalue and the x axis (rad, in (-pi/2, pi/2]).
float64 principal_angle

# Forces used as excitations (N, task axes, row-major n_exc x m) and, per excitation,
# the signed collinearity angle phi between force and displacement (rad, P1 eq. 5).
float64[] excitation_forces
float64[] collinearity_angles

# RMS of the fit residual dx_measured - K^-1 F over all samples (m).
float64 residual_rms
# Relative uncertainty of the estimate: residual-based standard error of the entries,
# divided by the largest entry of K (1 = no confidence, 0 = exact).
float64 relative_uncertainty
# Number of displacement samples used.
uint32 sample_count

# For comparison, the two model predictions at the configuration of the estimate:
# P1 eq. (8) K_x = J+^T K_q J+, and the compliance model K_x = (J K_q^-1 J^T)^-1.
StiffnessMatrix model_paper
StiffnessMatrix model_compliance
