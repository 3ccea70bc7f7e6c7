// A log of an arm held at rest in a few poses (SPEC §8 `identify`): per sample the link position
// q, the motor position θ and the motor torque u, grouped into rest poses. It is what
// analysis/identification.hpp fits K, the encoder offsets and the payload to.
//
// The file is CSV with a header naming the columns, in any order:
//   q1..qN, theta1..thetaN, u1..uN   required (rad, rad, Nm; N the arm's joints)
//   pose                             optional: a label grouping the samples of one rest pose
//                                    (consecutive or not); without it every row is one pose
//   dq1..dqN, dtheta1..dthetaN       optional velocities (rad/s): a sample that moves is refused
//   time                             optional, ignored
// Blank lines and lines starting with '#' are skipped. Anything else is an InputError naming the
// file, the line and the column (exit 2): a missing or unknown or repeated column, a row with the
// wrong number of cells, a cell that is not a finite number, too few poses, a pose not at rest.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ejtune {

/// When a pose counts as at rest. A rest pose's samples differ only by sensor noise; a pose
/// whose positions drift or whose velocities are not zero would bias K (u ≠ K(θ − q − o) there).
struct RestRules {
  /// Largest spread (max − min) of any q_j or θ_j over one pose's samples [rad]. Encoder noise is
  /// of the order of 1e-5 rad; 1 mrad is a hundred times that and still far below a move.
  double max_spread = 1e-3;
  /// Largest |q̇_j| or |θ̇_j| in any sample, when the log has velocity columns [rad/s].
  double max_speed = 1e-2;
  /// Fewest poses the fit accepts: two parameters (K_j, o_j) per joint and one degree of freedom
  /// left to estimate the noise from.
  int min_poses = 3;
};

/// One rest pose: the mean of its samples, and where it came from.
struct RestPose {
  std::string label;       ///< the `pose` cell, or the row's line number without a pose column
  int samples = 0;         ///< rows averaged
  int first_line = 0;      ///< 1-based lines of its first and last row
  int last_line = 0;
  Eigen::VectorXd q;       ///< mean link position [rad], N entries
  Eigen::VectorXd theta;   ///< mean motor position [rad], N entries
  Eigen::VectorXd u;       ///< mean motor torque [Nm], N entries
};

struct RestLog {
  std::string source;            ///< the file it was read from (messages)
  int dof = 0;                   ///< N
  int rows = 0;                  ///< samples read
  std::vector<RestPose> poses;   ///< in order of first appearance
};

/// Reads and checks the log at `path` for an N-joint arm. Throws InputError (file, line, column).
RestLog readRestLog(const std::string& path, int dof, const RestRules& rules = {});

/// The same from arrays (one row per sample: q, θ, u are samples × N; `pose` one label per sample,
/// empty: every sample its own pose). Rows are named "row R" (1-based) in messages, `source` the log.
RestLog restLogFromSamples(const Eigen::MatrixXd& q, const Eigen::MatrixXd& theta, const Eigen::MatrixXd& u,
                           const std::vector<std::string>& pose, const std::string& source, const RestRules& rules = {});

/// The same from CSV text; `path` names it in messages.
RestLog parseRestLog(const std::string& text, const std::string& path, int dof, const RestRules& rules = {});

}  // namespace ejtune
