# `cmake --install build --prefix P`: the ejtune executable, the layer libraries, their headers,
# the plug-ins and a CMake package, so that a downstream project writes
#   find_package(ejtune CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE ejtune::ejtune)
# and includes <ejtune/ejtune.hpp>.
#
#   P/bin/ejtune
#   P/<libdir>/libejtune_{model,analysis,parallel,tuner,reports}.a
#   P/<libdir>/ejtune/libejtune_{urdfdom,ipopt}.so           the plug-ins (model/plugin.hpp)
#   P/include/ejtune/ejtune.hpp, version.hpp                 the umbrella header, the version
#   P/include/ejtune/{controller,model,analysis,parallel,tuner,reports}/*.hpp    the layers' headers
#   P/<libdir>/cmake/ejtune/ejtuneConfig.cmake (+ Version, Targets, plugin_directory.cpp)
#
# Include paths: P/include for <ejtune/...>, and P/include/ejtune, because the headers include
# each other as "model/arm.hpp" (as the sources do). Rewriting every include to "ejtune/model/..."
# would touch every file of the project for no gain inside it; a downstream project should write
# <ejtune/ejtune.hpp> or <ejtune/model/arm.hpp>, which both work.
include(CMakePackageConfigHelpers)

set(EJTUNE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ejtune)

install(TARGETS ejtune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ejtune_controller ejtune_model ejtune_analysis ejtune_parallel ejtune_tuner ejtune_reports ejtune_library
        EXPORT ejtuneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ejtune_urdfdom ejtune_ipopt LIBRARY DESTINATION ${EJTUNE_PLUGIN_INSTALL_SUBDIR})

foreach(layer controller model analysis parallel tuner reports)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ejtune/${layer}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/include/ejtune/ejtune.hpp ${PROJECT_BINARY_DIR}/include/ejtune/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ejtune)

install(EXPORT ejtuneTargets NAMESPACE ejtune:: DESTINATION ${EJTUNE_CMAKE_DIR})
# A downstream executable is not next to the plug-ins: ejtuneConfig.cmake compiles this file into
# every target that links ejtune::ejtune, telling model/plugin.cpp where they were installed.
install(FILES ${PROJECT_SOURCE_DIR}/cmake/plugin_directory.cpp DESTINATION ${EJTUNE_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ejtuneConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ejtuneConfig.cmake
  INSTALL_DESTINATION ${EJTUNE_CMAKE_DIR}
  PATH_VARS EJTUNE_PLUGIN_INSTALL_SUBDIR EJTUNE_CMAKE_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ejtuneConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ejtuneConfig.cmake ${PROJECT_BINARY_DIR}/ejtuneConfigVersion.cmake
        DESTINATION ${EJTUNE_CMAKE_DIR})
