// What stage 2 and the feasible starts simulate a candidate on: every scenario on every plant of
// a set (SPEC §5 "Uncertainty": robust tuning minimises the worst case over scenarios × plants).
// Without uncertainty the set is the nominal plant alone. Case k is plant k / m on scenario k % m
// (m scenarios), so that a batch of cases is one flat, deterministic index range.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "model/elastic_plant.hpp"
#include "tuner/scenario_set.hpp"

namespace ejtune {

struct Candidate;

struct TuningCases {
  std::vector<const ElasticJointPlant*> plants;  ///< not owned; at least one
  std::vector<Scenario> scenarios;               ///< at least one
  /// With a digital controller: how far a candidate's sampled loop is beyond its margin (0: within;
  /// tuner/sampled_gate.hpp). Empty: no such constraint. A candidate beyond is not simulated.
  std::function<double(const Candidate&)> sampled_excess;

  TuningCases(const ElasticJointPlant& plant, std::vector<Scenario> s) : plants{&plant}, scenarios(std::move(s)) {}
  TuningCases(std::vector<const ElasticJointPlant*> p, std::vector<Scenario> s)
      : plants(std::move(p)), scenarios(std::move(s)) {}

  std::size_t size() const { return plants.size() * scenarios.size(); }
  const ElasticJointPlant& plant(std::size_t k) const { return *plants[k / scenarios.size()]; }
  const Scenario& scenario(std::size_t k) const { return scenarios[k % scenarios.size()]; }
};

}  // namespace ejtune
