# A task-space stiffness matrix K (or compliance C = K^-1), SI units (REP-103).
#
# F = K * dx, with F the wrench on the tool and dx its small displacement, both
# expressed in the axes named below (base-aligned unless header.frame_id says otherwise).

# Stamp and frame the axes are expressed in (usually base_link).
std_msgs/Header header

# Task-space axis names, in order, m of them: a subset of x, y, z, rx, ry, rz.
# e.g. [x, y] for P1's planar task, [x, y, z, rx, ry, rz] for the full 6-D task.
string[] axes

# Row-major m x m entries, m = len(axes).
# Stiffness units: N/m between two translations, N/rad between a translation and
# a rotation, N*m/rad between two rotations. For a compliance matrix the
# reciprocal units apply (m/N, rad/N, rad/(N*m)).
float64[] data
