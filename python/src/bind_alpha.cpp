// ejtune.Arm, load_arm(path) and alpha(arm, **options) (SPEC §3, §8 alpha).
#include "analysis/alpha.hpp"
#include "model/arm_file.hpp"
#include "support.hpp"

namespace ejtune::python {

void bindArmAndAlpha(py::module_& m) {
  py::class_<Arm>(m, "Arm", "an arm file, loaded (SPEC §9); immutable")
      .def_readonly("name", &Arm::name)
      .def_property_readonly("dof", &Arm::dof)
      .def_property_readonly("kind", [](const Arm& a) { return a.kind == ArmKind::planar ? "planar" : "urdf"; })
      .def_readonly("source_file", &Arm::source_file)
      .def_readonly("gravity", &Arm::gravity)
      .def_property_readonly("stiffness", [](const Arm& a) { return a.drives.stiffness; })
      .def_property_readonly("rotor_inertia", [](const Arm& a) { return a.drives.rotor_inertia; })
      .def("__repr__", [](const Arm& a) {
        return "<ejtune.Arm '" + a.name + "' " + std::to_string(a.dof()) + " joints from " + a.source_file + ">";
      });

  m.def("load_arm", &loadArmFile, py::arg("path"),
        "Loads an arm file (YAML, SPEC §9). Raises InputError naming the file, line and field.");

  py::class_<AlphaResult>(m, "AlphaResult", "the α bracket: lower ≤ α = sup‖∂g/∂q‖₂ ≤ upper")
      .def_readonly("lower", &AlphaResult::lower)
      .def_readonly("upper", &AlphaResult::upper)
      .def_readonly("argmax", &AlphaResult::argmax)
      .def_readonly("method", &AlphaResult::method)
      .def_readonly("evaluations", &AlphaResult::evaluations)
      .def_readonly("seconds", &AlphaResult::seconds)
      .def_readonly("certified", &AlphaResult::certified)
      .def_readonly("stop_reason", &AlphaResult::stop_reason)
      .def_readonly("domain", &AlphaResult::domain)
      .def("to_dict", [](const AlphaResult& r) { return toPython(r.toJson()); })
      .def("brief_report", &AlphaResult::briefReport)
      .def("full_report", &AlphaResult::fullReport)
      .def("__repr__", &AlphaResult::briefReport);

  m.def(
      "alpha",
      [](const Arm& given, py::kwargs kwargs) {
        Keywords kw("ejtune.alpha", kwargs);
        const Arm arm = adjustedArm(given, kw);
        AlphaOptions o;
        if (const auto method = kw.text("method")) {
          if (*method == "sampling") o.method = AlphaOptions::Method::sampling;
          else if (*method == "optimization") o.method = AlphaOptions::Method::optimization;
          else if (*method == "certified") o.method = AlphaOptions::Method::certified;
          else if (*method == "all") o.method = AlphaOptions::Method::all;
          else kw.fail("method", "must be sampling, optimization, certified or all, not '" + *method + "'");
        }
        if (const auto n = kw.count("samples", 0)) o.samples = *n;
        if (const auto s = kw.count("seed", 0)) o.seed = static_cast<std::uint64_t>(*s);
        if (const auto sampler = kw.text("sampler")) {
          if (*sampler == "uniform") o.sampler = AlphaOptions::Sampler::uniform;
          else if (*sampler != "sobol") kw.fail("sampler", "must be sobol or uniform, not '" + *sampler + "'");
        }
        o.relative_gap = kw.number("rtol", o.relative_gap);
        o.max_seconds = kw.number("max_seconds", o.max_seconds);
        if (const auto b = kw.count("max_boxes", 0)) o.max_boxes = *b;
        if (const auto bound = kw.text("bound")) {
          if (*bound == "planar") o.box_bound = AlphaOptions::BoxBound::planar_structure;
          else if (*bound == "enclosure") o.box_bound = AlphaOptions::BoxBound::enclosure;
          else if (*bound != "auto") kw.fail("bound", "must be auto, planar or enclosure, not '" + *bound + "'");
        }
        py::object callback;
        o.progress = progressFrom(kw, callback, o.on_progress);
        kw.finish();
        kw.raise(o.problem());
        if (o.box_bound == AlphaOptions::BoxBound::planar_structure && !arm.planar())
          kw.fail("bound", "planar needs a planar arm");
        return runInterruptible([&](const std::atomic<bool>* cancel) {
          AlphaOptions with_cancel = o;
          with_cancel.cancel = cancel;
          return computeAlpha(arm, with_cancel);
        });
      },
      py::arg("arm"),
      "α bracket over the joint domain (SPEC §3). Keywords as `ejtune alpha`: method, samples, seed, sampler, "
      "rtol, max_seconds, max_boxes, bound, progress, stiffness, payload, payload_at, mass_tolerance.");
}

}  // namespace ejtune::python
