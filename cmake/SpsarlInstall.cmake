# `cmake --install <build> --prefix P` installs the `spsarl` executable, the public headers, one
# static library per layer built, and the CMake package: P/lib/cmake/spsarl/ with
# spsarlConfig.cmake, spsarlConfigVersion.cmake, FindRandom123.cmake and one exported-targets
# file per layer (spsarl-<layer>-targets.cmake, namespace spsarl::). A consumer asks for the
# layers it needs, `find_package(spsarl REQUIRED COMPONENTS policy)`, and the config file looks
# for the third-party packages of those layers only (cmake/spsarlConfig.cmake.in).
include(CMakePackageConfigHelpers)

set(SPSARL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/spsarl)
get_property(SPSARL_INSTALLED_COMPONENTS GLOBAL PROPERTY SPSARL_LAYERS)

foreach(layer IN LISTS SPSARL_INSTALLED_COMPONENTS)
  install(TARGETS spsarl_${layer} EXPORT spsarl-${layer}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${layer}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT spsarl-${layer}-targets NAMESPACE spsarl:: DESTINATION ${SPSARL_INSTALL_CMAKEDIR})
endforeach()
if(TARGET spsarl)
  install(TARGETS spsarl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Headers: the whole public tree (a header of a layer that was not built is never included by
# the layers that were) and the generated version header.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/spsarl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/spsarl/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spsarl)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/spsarlConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/spsarlConfig.cmake
                              INSTALL_DESTINATION ${SPSARL_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/spsarlConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/spsarlConfig.cmake ${PROJECT_BINARY_DIR}/spsarlConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindRandom123.cmake
        DESTINATION ${SPSARL_INSTALL_CMAKEDIR})

# The MuJoCo model files the locomotion tasks embed, with their licence (MIT, OpenAI and the
# Farama Foundation): P/share/spsarl/mujoco/.
if(TARGET spsarl_mujoco)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/mujoco/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/spsarl/mujoco
          COMPONENT mujoco)
endif()
