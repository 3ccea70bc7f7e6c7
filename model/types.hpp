// Shared numeric types. Sizes are dynamic but bounded, so that scratch vectors and matrices live
// on the stack: the simulator's right-hand side then allocates nothing (see STYLE.md, Pinocchio).
#pragma once

#include <Eigen/Dense>

namespace ejtune {

/// Largest number of joints an arm may have. Bounded storage keeps the hot path allocation-free.
inline constexpr int kMaxDof = 16;

/// Joint-space vector (q, θ, g(q), ...), at most kMaxDof entries, stored inline.
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// Joint-space matrix (M(q), ∂g/∂q, ...), at most kMaxDof × kMaxDof, stored inline.
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
/// Link-and-motor vector (q̈, θ̈) of the complete model, at most 2·kMaxDof entries.
using Vec2N = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxDof, 1>;
/// Link-and-motor matrix of the complete model, at most 2·kMaxDof square.
using Mat2N = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxDof, 2 * kMaxDof>;

using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;
using MatRef = Eigen::Ref<Eigen::MatrixXd>;

}  // namespace ejtune
