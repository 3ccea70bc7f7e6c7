// `import ejtune` (SPEC §10): the module, its InputError and the plug-in directory hook.
#include "model/plugin.hpp"
#include "support.hpp"

#include "ejtune/version.hpp"

#ifndef EJTUNE_PYTHON_TO_PLUGINS
#define EJTUNE_PYTHON_TO_PLUGINS "../../../ejtune"
#endif

namespace py = pybind11;

PYBIND11_MODULE(_ejtune, m) {
  using namespace ejtune;
  m.doc() = "ejtune: tuning iterative gravity learning on robots with elastic joints";
  m.attr("__version__") = kVersion;

  // ejtune.InputError: a ValueError with what() of the library (file, line, field) and the
  // three as attributes.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error.ptr())(e.what());
      error.attr("file") = e.where();
      error.attr("line") = e.line();
      error.attr("field") = e.field();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    }
  });

  m.attr("_PLUGINS_FROM_PACKAGE") = EJTUNE_PYTHON_TO_PLUGINS;
  m.def("_add_plugin_directory", &addPluginDirectory, py::arg("directory"),
        "where the installed plug-ins are (the package's __init__ calls it)");
  m.def("loaded_plugins", &loadedPluginFiles, "the file each plug-in loaded so far came from");

  python::bindArmAndAlpha(m);
  python::bindCheck(m);
  python::bindSimulate(m);
  python::bindVerifyAndTune(m);
  python::bindRegion(m);
  python::bindController(m);
  python::bindIdentify(m);
}
