cmake_minimum_required(VERSION 3.22)
project(ejtune VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulator and the α search are the product.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(EJTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EJTUNE_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED)            # header-only: Odeint
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # urdfdom's XML reader: the lines of errors
# Every shared library costs each process its loading and page faults (issue 2: `simulate` is
# timed as a whole process). Where Debian ships a static archive of a C library, or of yaml-cpp,
# link that: GMP and MPFR (through CGAL, used only by `region`) and yaml-cpp.
find_library(GMP_STATIC NAMES libgmp.a)
find_library(MPFR_STATIC NAMES libmpfr.a)
if(GMP_STATIC AND MPFR_STATIC)
  set(GMP_LIBRARY_RELEASE ${GMP_STATIC} CACHE FILEPATH "GMP, static (CMakeLists.txt)" FORCE)
  set(GMP_LIBRARY_DEBUG ${GMP_STATIC} CACHE FILEPATH "GMP, static (CMakeLists.txt)" FORCE)
  set(MPFR_LIBRARIES ${MPFR_STATIC} CACHE FILEPATH "MPFR, static (CMakeLists.txt)" FORCE)
endif()
find_package(CGAL REQUIRED)
find_library(YAML_CPP_STATIC NAMES libyaml-cpp.a)
if(YAML_CPP_STATIC)
  set(EJTUNE_YAML ${YAML_CPP_STATIC})
else()
  set(EJTUNE_YAML yaml-cpp)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)  # GCC 12 -Wrestrict: false positives in std::string
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer over everything (ejtune, plug-ins, tests): for
# scripts/sanitize.sh, which builds in build-sanitize/ and runs the suite with the suppressions
# in tests/sanitize/. Not part of .ci/run (on two cores: a 30-minute build, an hour of tests).
option(EJTUNE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(EJTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(EJTUNE_STATIC_CXX_RUNTIME OFF CACHE BOOL "the sanitizers' runtimes need the shared libstdc++" FORCE)
endif()

# libFuzzer (issue 15): with clang, every object gets libFuzzer's coverage hooks plus ASan and
# UBSan, and tests/libfuzzer/ adds the fuzz targets (scripts/fuzz.sh builds only those).
option(EJTUNE_FUZZ "Build the libFuzzer targets in tests/libfuzzer (needs clang)" OFF)
if(EJTUNE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EJTUNE_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(EJTUNE_STATIC_CXX_RUNTIME OFF CACHE BOOL "the sanitizers' runtimes need the shared libstdc++" FORCE)
endif()

include(GNUInstallDirs)

# One static library per layer; each links only the layers before it (STYLE.md). The sources
# include each other as "model/arm.hpp", ...: in the build tree from the source root, once
# installed from P/include/ejtune (cmake/install.cmake), so the headers need no rewriting.
# Position-independent, so that the Python module (a shared object) and downstream shared
# libraries can link them; -fno-semantic-interposition keeps the optimizer's freedom of -fPIE
# (calls inside the library may be inlined: nothing interposes them).
function(ejtune_layer name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    set(scope PUBLIC)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${name} PRIVATE -fno-semantic-interposition)
  else()  # a layer that has only headers so far
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${name} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ejtune>)
  # The headers are C++20 (operator<=> and friends): consumers get the standard with the target,
  # not from a CMAKE_CXX_STANDARD of their own (issue 23: the default language broke them).
  target_compile_features(${name} ${scope} cxx_std_20)
endfunction()

# PUBLIC for a static layer, INTERFACE for a header-only one.
function(ejtune_link name)
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_link_libraries(${name} INTERFACE ${ARGN})
  else()
    target_link_libraries(${name} PUBLIC ${ARGN})
  endif()
endfunction()

# The deployable controller (SPEC §10): header-only, Eigen only, below everything that simulates it.
ejtune_layer(ejtune_controller controller)
ejtune_link(ejtune_controller Eigen3::Eigen)

ejtune_layer(ejtune_model model)
if(EJTUNE_SANITIZE)  # instrumented libraries need the sanitizers' runtimes in whatever links them
  target_link_options(ejtune_model INTERFACE -fsanitize=address,undefined)
  # ... and an installed consumer must compile with them too: Eigen allocates differently under
  # ASan (Memory.h: no EIGEN_MALLOC_ALREADY_ALIGNED), so an inline destructor compiled without it
  # frees what the library allocated with the wrong call (seen in install.package).
  target_compile_options(ejtune_model INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()
# yaml-cpp: the static archive in the build (see above); an installed package links the
# consumer's yaml-cpp target (ejtuneConfig.cmake finds it).
ejtune_link(ejtune_model ejtune_controller Eigen3::Eigen $<BUILD_INTERFACE:${EJTUNE_YAML}> $<INSTALL_INTERFACE:yaml-cpp>
            nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The version, from project() above: ejtune --version and <ejtune/version.hpp>. The umbrella
# header <ejtune/ejtune.hpp> lives in include/; both reach every layer through ejtune_model.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/ejtune/version.hpp @ONLY)
target_include_directories(ejtune_model PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Where the installed plug-ins are (model/plugin.cpp): <libdir>/ejtune of the configured prefix.
set(EJTUNE_PLUGIN_INSTALL_SUBDIR ${CMAKE_INSTALL_LIBDIR}/ejtune)
target_compile_definitions(ejtune_model PRIVATE
  EJTUNE_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/ejtune" EJTUNE_PLUGIN_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

# Plug-ins (model/plugin.hpp): libraries that only some commands need, loaded when first used
# rather than linked into every ejtune process. urdfdom reads `kind: urdf` arms; Ipopt (with
# MUMPS, LAPACK, libgfortran) is stage 1 of `tune` — linked, it cost each process ~4 ms.
function(ejtune_plugin target source)
  add_library(${target} MODULE ${PROJECT_SOURCE_DIR}/${source})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARGN})
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()
ejtune_plugin(ejtune_urdfdom model/urdfdom/urdf_plugin.cpp PkgConfig::URDFDOM PkgConfig::TINYXML)
ejtune_plugin(ejtune_ipopt tuner/ipopt/ipopt_plugin.cpp PkgConfig::IPOPT)
target_compile_definitions(ejtune_model PRIVATE EJTUNE_URDF_PLUGIN_BUILD_PATH="$<TARGET_FILE:ejtune_urdfdom>")
add_dependencies(ejtune_model ejtune_urdfdom)

ejtune_layer(ejtune_analysis analysis)
# Boost 1.74's uBLAS, which Odeint's rosenbrock4 works on, calls std::allocator::construct, gone
# in C++20: the one file that holds it is C++17 (the standard's last flag wins; the ABI is the same).
set_source_files_properties(${PROJECT_SOURCE_DIR}/analysis/rosenbrock_stepper.cpp PROPERTIES COMPILE_OPTIONS -std=gnu++17)
ejtune_link(ejtune_analysis ejtune_model Boost::boost NLopt::nlopt Threads::Threads)

# The parallel-execution layer (STYLE.md: shared machinery below the layers that use it): the
# thread pool, the task executor and message passing among mpirun's ranks, for tuner/ and reports/.
ejtune_layer(ejtune_parallel parallel)
ejtune_link(ejtune_parallel ejtune_model Threads::Threads)

ejtune_layer(ejtune_tuner tuner)
ejtune_link(ejtune_tuner ejtune_analysis ejtune_parallel)
target_compile_definitions(ejtune_tuner PRIVATE
  EJTUNE_IPOPT_PLUGIN_BUILD_PATH="$<TARGET_FILE:ejtune_ipopt>")
add_dependencies(ejtune_tuner ejtune_ipopt)

# MPI (issue 14): under `mpirun -n N`, region and verify share their simulations among N ranks
# (parallel/task_executor.hpp). OpenMPI sits behind a plug-in that only a process started by mpirun
# loads: linked, its libraries cost every ejtune process ~2.6 ms (parallel/message_passing.hpp).
find_package(MPI COMPONENTS CXX)
option(EJTUNE_MPI "Share region and verify simulations among mpirun's ranks (OpenMPI)" ${MPI_CXX_FOUND})
if(EJTUNE_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "EJTUNE_MPI is ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
  endif()
  ejtune_plugin(ejtune_mpi parallel/mpi/mpi_plugin.cpp MPI::MPI_CXX)
  target_compile_definitions(ejtune_mpi PRIVATE OMPI_SKIP_MPICXX)  # the C API alone
  target_compile_definitions(ejtune_parallel PRIVATE EJTUNE_HAVE_MPI
    EJTUNE_MPI_PLUGIN_BUILD_PATH="$<TARGET_FILE:ejtune_mpi>")
  add_dependencies(ejtune_parallel ejtune_mpi)
endif()

ejtune_layer(ejtune_reports reports)
ejtune_link(ejtune_reports ejtune_tuner CGAL::CGAL)

# The whole library, for downstream projects (ejtune::ejtune) and the Python module.
add_library(ejtune_library INTERFACE)
target_link_libraries(ejtune_library INTERFACE ejtune_reports)
set_target_properties(ejtune_library PROPERTIES EXPORT_NAME ejtune)
add_library(ejtune::ejtune ALIAS ejtune_library)

file(GLOB cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
add_executable(ejtune ${cli_sources})
target_link_libraries(ejtune PRIVATE ejtune_reports CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(ejtune PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The C++ runtime linked in: loading and relocating libstdc++.so cost each ejtune process 1.5-5 ms
# of a ~10-ms `simulate` (bench/compare_scipy.sh, A/B in the same hyperfine batches). The
# plug-ins keep their own shared runtime; nothing but plain data, virtual calls and no exceptions
# crosses that boundary (model/plugin.hpp).
option(EJTUNE_STATIC_CXX_RUNTIME "Link libstdc++ and libgcc into ejtune statically" ON)
if(EJTUNE_STATIC_CXX_RUNTIME)
  target_link_options(ejtune PRIVATE -static-libstdc++ -static-libgcc)
endif()

# The Python module (python/): ON when pybind11 and the interpreter's headers are found. The
# interpreter is Debian's /usr/bin/python3 (with numpy; a pyenv python on PATH may lack it)
# unless Python3_EXECUTABLE says otherwise; pybind11 is told to use the same (FindPython).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for and tested with")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND AND Python3_FOUND)
  set(ejtune_python_default ON)
else()
  set(ejtune_python_default OFF)
endif()
option(EJTUNE_PYTHON "Build the Python module (pybind11)" ${ejtune_python_default})
if(EJTUNE_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/install.cmake)

if(EJTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EJTUNE_FUZZ)
  add_subdirectory(tests/libfuzzer)
endif()
if(EJTUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
