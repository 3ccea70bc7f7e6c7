find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ejtune_reports benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE EJTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

# The independent MuJoCo reference for spatial (URDF) arms (bench/reference/mujoco_elastic.cpp):
# built only where MuJoCo is installed (Debian: libmujoco-dev, scripts/install-deps.sh). It links
# MuJoCo alone, nothing of ejtune: it is the outside check of ejtune's URDF dynamics and simulator.
find_library(MUJOCO_LIB mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(MUJOCO_LIB AND MUJOCO_INCLUDE_DIR)
  add_executable(mujoco_elastic ${CMAKE_CURRENT_SOURCE_DIR}/reference/mujoco_elastic.cpp)
  target_include_directories(mujoco_elastic PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_elastic PRIVATE ${MUJOCO_LIB})
  message(STATUS "MuJoCo found (${MUJOCO_LIB}): building the reference simulator mujoco_elastic")
else()
  message(STATUS "MuJoCo not found: the reference simulator mujoco_elastic is not built "
                 "(install libmujoco-dev; cli.mujoco_reference will fail)")
endif()
