find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per *_test.cpp file, so that each test file reads as a specification of one part.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ejtune_reports GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    EJTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" EJTUNE_BINARY="$<TARGET_FILE:ejtune>")
  add_dependencies(${name} ejtune)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# examples/deploy_loop.cpp (README "Deploying the gains"): the control loop a user writes around
# the deployable controller, compiled as a downstream program would be (ejtune::ejtune) and run
# on a 2R arm with a 1-kHz controller: block. It exits 0 only when the arm has converged.
add_executable(deploy_loop ${PROJECT_SOURCE_DIR}/examples/deploy_loop.cpp)
target_link_libraries(deploy_loop PRIVATE ejtune::ejtune)
add_test(NAME example.deploy_loop
         COMMAND deploy_loop ${CMAKE_CURRENT_SOURCE_DIR}/data/deploy-2r.yaml
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/deploy-2r-gains.yaml 0.5,-0.3 8)
set_tests_properties(example.deploy_loop PROPERTIES FAIL_REGULAR_EXPRESSION "did not converge" TIMEOUT 120)

# Scripted tests (whole-command checks, the independent Python reference).
file(GLOB script_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${script_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:ejtune> ${CMAKE_SOURCE_DIR})
  # A script that cannot run here (no mpirun, a build without MPI) exits 77: skipped, not passed.
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# A sanitizer build (scripts/sanitize.sh): Python itself is not instrumented, so the sanitizers'
# runtimes must be loaded before the module is; and the interpreter keeps its allocations to the end.
set(ejtune_python_env)
if(EJTUNE_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ejtune_python_env "LD_PRELOAD=${asan_runtime} ${ubsan_runtime}" "ASAN_OPTIONS=detect_leaks=0")
endif()

# The Python module's pytest suite (tests/python/), on the build tree's module.
if(EJTUNE_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${EJTUNE_PYTHON_BUILD_DIR};EJTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR};${ejtune_python_env}")
endif()

# The package: install into an empty prefix, build tests/downstream/ against it and import the
# Python module from it. It hides the build tree's plug-ins while it runs, so it runs alone.
add_test(NAME install.package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_COMMAND} ${Python3_EXECUTABLE})
set_tests_properties(install.package PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
