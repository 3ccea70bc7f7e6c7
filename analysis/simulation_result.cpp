#include "analysis/simulation_result.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "model/input_error.hpp"
#include "model/output_file.hpp"
#include "model/sampling_rules.hpp"

namespace ejtune {

nlohmann::json toJsonArray(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

double SimulationResult::tailError(double from) const {
  for (const auto& [t, error] : tail)  // the first sample from `from` on is the largest of them
    if (t >= from) return error;
  return 0.0;
}

namespace {

nlohmann::json fastForwardJson(const FastForward& f) {
  return {{"from", f.from},           {"period", f.period},         {"updates", f.updates},
          {"last_update", f.last_update}, {"deviation", f.deviation}, {"resolution", f.resolution}};
}

// What the text says of a fast-forwarded rest: the updates it stands for, and why it is constant.
std::string fastForwardText(const FastForward& f, size_t simulated, double end, double error) {
  std::ostringstream s;
  s.precision(10);
  if (f.updates == 1)
    s << "  update " << simulated + 1 << " at t = " << f.last_update << " s (fast-forwarded): error " << error
      << " rad\n";
  else if (f.updates > 1)
    s << "  updates " << simulated + 1 << " to " << simulated + f.updates << " at t = " << f.from + f.period << ", "
      << f.from + 2 * f.period << ", .., " << f.last_update << " s (fast-forwarded): error " << error << " rad each\n";
  s << "  fast-forward: from t = " << f.from << " s the run sat at its fixed point (within " << f.deviation
    << " rad of it, resolution " << f.resolution << " rad; the update there changed θ_d and u by nothing beyond it),"
    << " so the remaining " << end - f.from << " s were not integrated\n";
  return s.str();
}

}  // namespace

nlohmann::json SimulationResult::toJson() const {
  nlohmann::json j;
  j["controller"] = controller;
  if (sampling.sampled()) j["sampling"] = samplingJson(sampling);
  j["updates"] = nlohmann::json::array();
  for (const auto& u : updates) {
    j["updates"].push_back({{"time", u.time},
                            {"q", toJsonArray(u.q)},
                            {"theta", toJsonArray(u.theta)},
                            {"u", toJsonArray(u.u)},
                            {"theta_d", toJsonArray(u.theta_d)},
                            {"error", u.error}});
  }
  j["final"] = {{"time", final_time},
                {"q", toJsonArray(final_q)},
                {"theta", toJsonArray(final_theta)},
                {"error", final_error}};
  j["converged"] = converged;
  j["convergence_time"] = convergence_time ? nlohmann::json(*convergence_time) : nlohmann::json();
  j["diverged"] = diverged;
  if (diverged) {
    j["divergence_time"] = divergence_time ? nlohmann::json(*divergence_time) : nlohmann::json();
    j["divergence_reason"] = divergence_reason;
  }
  if (fast_forward) j["fast_forward"] = fastForwardJson(*fast_forward);
  if (!stop_reason.empty()) j["stopped"] = stop_reason;
  if (cut_off) j["cut_off"] = true;
  j["peak_torque"] = toJsonArray(peak_torque);
  j["peak_demanded_torque"] = toJsonArray(peak_demanded_torque);
  j["torque_limited"] = torque_limited;
  j["peak_deflection"] = toJsonArray(peak_deflection);
  j["peak_speed"] = toJsonArray(peak_speed);
  j["peak_spring_torque"] = toJsonArray(peak_spring_torque);
  j["saturated_time"] = toJsonArray(saturated_time);
  j["limits"] = limitsJson(limits);
  j["within_limits"] = withinLimits();
  j["limit_exceeded"] = limit_exceeded.empty() ? nlohmann::json()
                                               : nlohmann::json{{"limit", limit_exceeded}, {"time", *limit_exceeded_time}};
  j["steps"] = steps;
  if (!integrator.empty()) j["integrator"] = integrator;
  if (stiffness)
    j["stiff"] = {{"spectral_radius", stiffness->spectral_radius},
                  {"explicit_steps", stiffness->explicit_steps},
                  {"cause", stiffness->cause()}};
  if (refused) j["refused"] = true;
  return j;
}

nlohmann::json limitsJson(const ActuatorLimits& limits) {
  auto vector = [](const Eigen::VectorXd& v) { return v.size() ? toJsonArray(v) : nlohmann::json(); };
  return {{"torque", vector(limits.torque)}, {"speed", vector(limits.speed)},
          {"spring_torque", vector(limits.spring_torque)}};
}

std::string SimulationResult::peaksReport() const {
  std::ostringstream s;
  s.precision(5);
  auto limit = [](const Eigen::VectorXd& l, int i) -> std::string {
    if (!l.size()) return "";
    std::ostringstream o;
    o.precision(5);
    o << " (limit " << l[i] << ")";
    return o.str();
  };
  s << "  per joint: peak demanded / applied torque [Nm], link speed [rad/s], spring torque K·δ [Nm], time saturated [s]\n";
  for (int i = 0; i < peak_torque.size(); ++i)
    s << "    joint " << i + 1 << ": " << peak_demanded_torque[i] << " / " << peak_torque[i] << limit(limits.torque, i)
      << ", " << peak_speed[i] << limit(limits.speed, i) << ", " << peak_spring_torque[i]
      << limit(limits.spring_torque, i) << ", " << saturated_time[i] << "\n";
  s << "  limits: " << (limits.any() ? (withinLimits() ? std::string("every peak within its limit")
                                                        : limit_exceeded + " exceeded at t = " +
                                                              std::to_string(*limit_exceeded_time) + " s")
                                     : std::string("none"))
    << "\n";
  return s.str();
}

std::string SimulationResult::briefReport() const {
  std::ostringstream s;
  s << controller;
  if (sampling.sampled()) s << " (sampled: " << samplingText(sampling) << ")";
  s << ": ";
  if (diverged)
    s << "diverged at t = " << (divergence_time ? *divergence_time : final_time) << " s ("
      << divergence_reason << ")";
  else if (converged && !stop_reason.empty())
    s << "converged at t = " << *convergence_time << " s (the band held to t = " << final_time
      << " s, where the run was cut: " << stop_reason << ")";
  else if (!stop_reason.empty())
    s << "stopped at t = " << final_time << " s (" << stop_reason << ")";
  else if (converged)
    s << "converged at t = " << *convergence_time << " s";
  else if (cut_off)
    s << "still outside the band at t = " << final_time << " s, past the cut-off";
  else
    s << "did not converge within " << final_time << " s";
  s << ", " << updateCount() << " updates";
  if (fast_forward) s << " (fast-forwarded from t = " << fast_forward->from << " s, at its fixed point)";
  s << ", final error " << final_error << " rad, peak torque [";
  for (int i = 0; i < peak_torque.size(); ++i) s << (i ? ", " : "") << peak_torque[i];
  s << "] Nm";
  if (!withinLimits()) s << "; " << limit_exceeded << " exceeded";
  return s.str();
}

std::string SimulationResult::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n";
  for (size_t i = 0; i < updates.size(); ++i)
    s << "  update " << i + 1 << " at t = " << updates[i].time << " s: error " << updates[i].error
      << " rad\n";
  if (fast_forward)
    s << fastForwardText(*fast_forward, updates.size(), final_time, updates.empty() ? 0.0 : updates.back().error);
  s << peaksReport();
  s << "  integrator: " << (integrator.empty() ? "" : integrator + ", ") << steps << " steps, " << rejected_steps
    << " rejected\n";
  if (stiffness)
    s << "  stiff: " << stiffness->cause() << "; an explicit stepper would need about "
      << stiffness->explicit_steps << " steps\n";
  return s.str();
}

void TimeSeries::writeCsv(const std::string& path, const Eigen::VectorXd& q_desired) const {
  std::ostringstream out;
  out << "t";
  const char* groups[] = {"q", "theta", "qdot", "thetadot"};
  for (const char* g : groups)
    for (int i = 0; i < dof; ++i) out << "," << g << i + 1;
  for (int i = 0; i < dof; ++i) out << ",u" << i + 1;
  for (int i = 0; i < dof; ++i) out << ",delta" << i + 1;
  out << ",error\n";
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.10g", v);
    out << buf;
  };
  for (size_t k = 0; k < time.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.10g", time[k]);
    out << buf;
    for (int i = 0; i < 4 * dof; ++i) put(state[k][i]);
    for (int i = 0; i < dof; ++i) put(torque[k][i]);
    for (int i = 0; i < dof; ++i) put(state[k][dof + i] - state[k][i]);
    put((q_desired - state[k].head(dof)).norm());
    out << "\n";
  }
  writeFileAtomically(path, out.str());
}

}  // namespace ejtune
