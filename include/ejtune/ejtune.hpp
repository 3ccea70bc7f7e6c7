// ejtune as a library (SPEC §10): everything a downstream program needs, behind one include.
//
//   #include <ejtune/ejtune.hpp>
//   const ejtune::Arm arm = ejtune::loadArmFile("arms/seed-3r.yaml");   // throws InputError
//   const ejtune::AlphaResult a = ejtune::computeAlpha(arm, ejtune::AlphaOptions{});
//
// Each analysis takes an options struct (every field has a default; validate() throws the
// InputError the command line would print) and returns a result with toJson(), briefReport()
// and fullReport(). Bad input throws ejtune::InputError (a std::runtime_error) whose what()
// names the file, the line and the field.
#pragma once

#include "ejtune/version.hpp"

#include "model/arm.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"
#include "model/input_error.hpp"
#include "model/plugin.hpp"

#include "analysis/alpha.hpp"
#include "analysis/check.hpp"
#include "analysis/gain_set.hpp"
#include "analysis/identification.hpp"
#include "analysis/pose_plan.hpp"
#include "controller/iterative_controller.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/pd_gravity_controller.hpp"
#include "analysis/pid_controller.hpp"
#include "analysis/simulator.hpp"

#include "tuner/plant_verification.hpp"
#include "tuner/scenario_set.hpp"
#include "parallel/thread_pool.hpp"
#include "tuner/tuner.hpp"
#include "tuner/verification.hpp"

#include "reports/region_report.hpp"
