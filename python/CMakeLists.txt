# The Python module (SPEC §10): `import ejtune`, pybind11 over the static layers.
#   build tree: build/python/ejtune/{__init__.py, _ejtune*.so}  (PYTHONPATH=build/python)
#   installed:  P/${EJTUNE_PYTHON_INSTALL_DIR}/ejtune/...       (PYTHONPATH=P/lib/python3/dist-packages)
# Python3 and pybind11 were found by the top-level CMakeLists.txt (Python3_EXECUTABLE).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# Where the package goes, relative to the prefix: Debian's dist-packages layout (Python3_SITEARCH
# is /usr/lib/python3/dist-packages: its part below /usr).
string(REGEX REPLACE "^/usr/(local/)?" "" ejtune_python_default "${Python3_SITEARCH}")
if(IS_ABSOLUTE "${ejtune_python_default}")
  set(ejtune_python_default lib/python3/dist-packages)
endif()
set(EJTUNE_PYTHON_INSTALL_DIR ${ejtune_python_default} CACHE STRING "Python package directory, relative to the prefix")

file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(ejtune_python MODULE ${module_sources})
# The executable links GMP, MPFR and yaml-cpp statically (CMakeLists.txt); Debian's archives of
# them are not position-independent, so a shared module cannot. Named first on its link line, the
# shared libraries resolve those symbols and the archives further on are left unused (kept on the
# line by --no-as-needed: nothing before them refers to them yet).
foreach(lib gmp mpfr yaml-cpp)
  find_library(EJTUNE_SHARED_${lib} NAMES lib${lib}.so)
  if(EJTUNE_SHARED_${lib})
    list(APPEND ejtune_python_shared ${EJTUNE_SHARED_${lib}})
  endif()
endforeach()
target_link_libraries(ejtune_python PRIVATE
  -Wl,--push-state,--no-as-needed ${ejtune_python_shared} -Wl,--pop-state ejtune::ejtune)
set_target_properties(ejtune_python PROPERTIES OUTPUT_NAME _ejtune
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/ejtune)
# The plug-ins, seen from the installed package directory (model/plugin.hpp): relative, so the
# prefix may be anywhere.
file(RELATIVE_PATH ejtune_python_to_plugins /prefix/${EJTUNE_PYTHON_INSTALL_DIR}/ejtune
     /prefix/${EJTUNE_PLUGIN_INSTALL_SUBDIR})
target_compile_definitions(ejtune_python PRIVATE
  EJTUNE_PYTHON_TO_PLUGINS="${ejtune_python_to_plugins}")

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/ejtune/__init__.py ${PROJECT_BINARY_DIR}/python/ejtune/__init__.py COPYONLY)
install(TARGETS ejtune_python LIBRARY DESTINATION ${EJTUNE_PYTHON_INSTALL_DIR}/ejtune)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/ejtune/__init__.py DESTINATION ${EJTUNE_PYTHON_INSTALL_DIR}/ejtune)
set(EJTUNE_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
