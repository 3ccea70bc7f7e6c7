// ejtune.identify(arm, data) and ejtune.plan_rest_poses(arm, poses) (SPEC §8 identify, §10).
#include <cmath>

#include "analysis/identification.hpp"
#include "analysis/pose_plan.hpp"
#include "support.hpp"

namespace ejtune::python {
namespace {

// The values of estimates as numpy: NaN where undetermined.
Eigen::VectorXd values(const std::vector<Estimate>& e) {
  Eigen::VectorXd v(e.size());
  for (size_t i = 0; i < e.size(); ++i) v[i] = e[i].value ? *e[i].value : NAN;
  return v;
}
Eigen::VectorXd errors(const std::vector<Estimate>& e) {
  Eigen::VectorXd v(e.size());
  for (size_t i = 0; i < e.size(); ++i) v[i] = e[i].value ? e[i].standard_error : NAN;
  return v;
}
Eigen::MatrixXd intervals(const std::vector<Estimate>& e) {
  Eigen::MatrixXd m(e.size(), 2);
  for (size_t i = 0; i < e.size(); ++i)
    m.row(i) = e[i].value ? Eigen::RowVector2d(e[i].lower, e[i].upper) : Eigen::RowVector2d(NAN, NAN);
  return m;
}

bool payloadKeyword(Keywords& kw) {
  const auto payload = kw.text("payload");
  if (!payload || *payload == "fit") return true;
  if (*payload == "none") return false;
  kw.fail("payload", "must be fit or none, not '" + *payload + "'");
}

Eigen::MatrixXd samplesKeyword(Keywords& kw, const std::string& name, int n) {
  py::handle h = kw.take(name);
  if (!h) kw.fail(name, "is needed (one row per sample, " + std::to_string(n) + " columns) when data is not a file");
  Eigen::MatrixXd m;
  try {
    m = h.cast<Eigen::MatrixXd>();
  } catch (const py::cast_error&) {
    kw.fail(name, "must be a 2-D array of numbers (samples × joints)");
  }
  return m;
}

RestLog logFrom(const Arm& arm, const py::object& data, Keywords& kw, const RestRules& rules) {
  if (!data.is_none()) return readRestLog(data.cast<std::string>(), arm.dof(), rules);
  const Eigen::MatrixXd q = samplesKeyword(kw, "q", arm.dof()), theta = samplesKeyword(kw, "theta", arm.dof()),
                        u = samplesKeyword(kw, "u", arm.dof());
  std::vector<std::string> labels;
  if (py::handle pose = kw.take("pose"))
    for (py::handle label : pose) labels.push_back(py::str(label));
  return restLogFromSamples(q, theta, u, labels, kw.where(), rules);
}

void bindIdentificationResult(py::module_& m) {
  py::class_<IdentificationResult>(m, "IdentificationResult",
                                   "K, encoder offsets and payload from rest poses; NaN where undetermined")
      .def_property_readonly("stiffness", [](const IdentificationResult& r) { return values(r.stiffness); })
      .def_property_readonly("stiffness_stderr", [](const IdentificationResult& r) { return errors(r.stiffness); })
      .def_property_readonly("stiffness_interval", [](const IdentificationResult& r) { return intervals(r.stiffness); })
      .def_property_readonly("offset", [](const IdentificationResult& r) { return values(r.offset); })
      .def_property_readonly("offset_stderr", [](const IdentificationResult& r) { return errors(r.offset); })
      .def_property_readonly("offset_interval", [](const IdentificationResult& r) { return intervals(r.offset); })
      .def_property_readonly("payload_mass", [](const IdentificationResult& r) {
        return r.payload_fitted && r.payload_mass.value ? py::object(py::float_(*r.payload_mass.value)) : py::none();
      })
      .def_property_readonly("payload_at", [](const IdentificationResult& r) { return values(r.payload_at); })
      .def_property_readonly("payload_at_stderr", [](const IdentificationResult& r) { return errors(r.payload_at); })
      .def_readonly("condition_number", &IdentificationResult::condition_number)
      .def_readonly("residual_rms", &IdentificationResult::residual_rms)
      .def_readonly("poses", &IdentificationResult::poses)
      .def_property_readonly("undetermined", &IdentificationResult::undetermined)
      .def("to_dict", [](const IdentificationResult& r) { return toPython(r.toJson()); })
      .def("brief_report", &IdentificationResult::briefReport)
      .def("full_report", &IdentificationResult::fullReport)
      .def("__repr__", &IdentificationResult::briefReport);
}

void bindPosePlan(py::module_& m) {
  py::class_<PosePlan>(m, "PosePlan", "D-optimal rest poses for identify, with the standard errors they promise")
      .def_property_readonly("poses", [](const PosePlan& p) { return toMatrix(p.poses, 0, p.poses.front().size()); })
      .def_readonly("undeterminable", &PosePlan::undeterminable)
      .def_readonly("criterion", &PosePlan::criterion)
      .def("poses_yaml", &PosePlan::posesYaml)
      .def("to_dict", [](const PosePlan& p) { return toPython(p.toJson()); })
      .def("brief_report", &PosePlan::briefReport)
      .def("full_report", &PosePlan::fullReport)
      .def("__repr__", &PosePlan::briefReport);
}

}  // namespace

void bindIdentify(py::module_& m) {
  bindIdentificationResult(m);
  bindPosePlan(m);
  m.def(
      "identify",
      [](const Arm& arm, const py::object& data, py::kwargs kwargs) {
        Keywords kw("ejtune.identify", kwargs);
        RestRules rules;
        rules.max_spread = kw.number("rest_spread", rules.max_spread);
        rules.max_speed = kw.number("rest_speed", rules.max_speed);
        IdentificationOptions options;
        options.payload = payloadKeyword(kw);
        const RestLog log = logFrom(arm, data, kw, rules);
        kw.finish();
        return identify(arm, log, options);
      },
      py::arg("arm"), py::arg("data") = py::none(),
      "K, encoder offsets and payload from rest poses (SPEC §8 identify). data: a CSV log's path, or keywords "
      "q=, theta=, u= (samples × joints arrays) and pose= (one label per sample). Keywords: payload ('fit' or "
      "'none'), rest_spread, rest_speed.");
  m.def(
      "plan_rest_poses",
      [](const Arm& arm, int poses, py::kwargs kwargs) {
        Keywords kw("ejtune.plan_rest_poses", kwargs);
        PosePlanOptions o;
        o.poses = poses;
        if (const auto c = kw.count("candidates", 1)) o.candidates = static_cast<int>(*c);
        if (const auto p = kw.count("max_passes", 1)) o.max_passes = static_cast<int>(*p);
        if (const auto s = kw.count("seed", 0)) o.seed = static_cast<std::uint64_t>(*s);
        if (const auto s = kw.count("samples_per_pose", 1)) o.noise.samples = static_cast<int>(*s);
        o.noise.encoder = kw.number("encoder_noise", o.noise.encoder);
        o.noise.torque = kw.number("torque_noise", o.noise.torque);
        o.payload = payloadKeyword(kw);
        kw.finish();
        if (auto problem = o.problem()) {
          if (problem->flag == "plan") problem->flag = "poses";
          kw.raise(problem);
        }
        return planRestPoses(arm, o);
      },
      py::arg("arm"), py::arg("poses") = 12,
      "D-optimal rest poses for identify (SPEC §8 identify --plan). Keywords: candidates, max_passes, seed, "
      "encoder_noise, torque_noise, samples_per_pose, payload.");
}

}  // namespace ejtune::python
