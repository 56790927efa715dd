# A tool stiffness identified from measured displacement under known force (SI units).

std_msgs/Header header

# Identification method: static_lsq, wavelet_column, online_rls.
string method
# False if the estimate was refused; reason says why (saturated sensor, force too small,
# excitations not independent, stale input, ...). A refused estimate leaves stiffness empty.
bool valid
string reason

# Estimated stiffness K_x (N/m for translations) and its inverse, the compliance C_x (m/N).
# Method wavelet_column measures one displacement direction C_x F only, not a full matrix: it
# leaves both empty and reports the deviation fields below.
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

# Method wavelet_column (P1 Figs 12-13: one constant force during null-space motion): deviation
# e(t) = |dx_lowpassed(t) - K_x(q(t))^-1 F| between the wavelet-low-passed measured displacement
# and each model's displacement, its maximum and RMS over the run (m). NaN for the other methods.
float64 deviation_max_compliance
float64 deviation_rms_compliance
float64 deviation_max_paper
float64 deviation_rms_paper
# Wavelet approximation level actually used (P1: 10; less for a short series); 0 for other methods.
uint8 wavelet_level
# Method online_rls: time constant T of the exponential forgetting (s); the estimate describes
# the centroid of its window and is stamped T before its newest sample. 0 for other methods.
float64 time_constant
# Time span of the samples behind the estimate (s).
float64 duration
