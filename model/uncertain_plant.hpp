// The plants of an uncertain arm (SPEC §5 "Uncertainty"): a concrete Arm for given parameter
// values, the corners that matter, and the vertices of the gravity-parameter box.
//
// Parameters and where they enter:
//   payload mass m_p   a point mass on the last link, merged into that link's mass, centre of mass
//                      and inertia (parallel-axis rule);
//   mass scale f_i     link i's mass and its inertia about its centre of mass × f_i (the centre of
//                      mass stays where it is; rotor masses are drive data and are not scaled);
//   stiffness scale    K_i × s_i.
// g(q) is affine in (m_p, f_1, …, f_N) jointly: U(q) = g0 Σ_i f_i m_i h_i(q) + g0 m_p h_p(q) + U_r(q),
// with h_i, h_p the heights of the centres of mass and of the payload (pure geometry) and U_r
// the rotor masses' part. analysis/alpha_uncertain.hpp builds on that.
#pragma once

#include <random>
#include <vector>

#include "model/arm.hpp"

namespace ejtune {

/// Where the payload sits: the `at` given, else the default (planar: the last link's tip
/// [l_N, 0]; URDF: the origin of the last link's frame).
Eigen::VectorXd payloadPosition(const Arm& arm);

/// The concrete plant: the nominal arm with these parameter values. The result has no
/// uncertainty of its own. Throws std::invalid_argument for parameters of the wrong size or sign.
Arm plantFor(const Arm& arm, const PlantParameters& parameters);

/// (1 − r_K) K: the softest springs of the set, whose λ_min is the worst case of condition (a).
Eigen::VectorXd softestStiffness(const Arm& arm);

/// Heaviest payload, heaviest links (1 + r_m) and softest springs (1 − r_K).
PlantParameters heaviestSoftestCorner(const Arm& arm);
/// Lightest payload, lightest links (1 − r_m) and stiffest springs (1 + r_K).
PlantParameters lightestStiffestCorner(const Arm& arm);

/// The vertices of the box of the parameters that g depends on — payload mass ∈ {lo, hi} and
/// every f_i ∈ {1 − r_m, 1 + r_m} — with the nominal stiffness. A dimension without width
/// (lo = hi, r_m = 0) is not doubled: 1, 2, 2^N or 2^(N+1) vertices.
std::vector<PlantParameters> gravityParameterVertices(const Arm& arm);

/// A plant drawn uniformly from the parameter box (independent coordinates), reproducible from
/// the generator's state.
PlantParameters samplePlant(const Arm& arm, std::mt19937_64& rng);

}  // namespace ejtune
