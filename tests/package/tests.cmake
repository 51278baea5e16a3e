# The installed package (label `package`): `cmake --install` of this build tree into a temporary
# prefix, then projects of their own built against it with find_package, as a user would.
#   package.custom_env      experiments/custom_env built against the prefix, trained under
#                           mpirun -np 2, its HDF5 log checked, stopped and resumed bit-identically
#   package.core_consumer   COMPONENTS policy (the numeric core) only, with every other dependency made unfindable;
#                           the version file; a component whose dependency is missing
#   package.subdirectory    add_subdirectory(spsarl) with the optional dependencies unfindable
#                           configures and builds the core alone
#   package.umbrella_headers  the public tree's shape (umbrella_headers.sh), no build needed
# and the build targets spsarl_umbrella_<layer>, which compile every umbrella header on its own
# with only the public include paths of its layer, as an installed package offers them.
add_test(NAME package.umbrella_headers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/umbrella_headers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(package.umbrella_headers PROPERTIES LABELS "package;quick" TIMEOUT 60)
get_property(spsarl_layers GLOBAL PROPERTY SPSARL_LAYERS)
foreach(layer IN LISTS spsarl_layers)
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/spsarl/${layer}.hpp)
    set(umbrella_cpp ${CMAKE_CURRENT_BINARY_DIR}/umbrella/${layer}.cpp)
    file(CONFIGURE OUTPUT ${umbrella_cpp} CONTENT "#include \"spsarl/${layer}.hpp\"\n")
    add_library(spsarl_umbrella_${layer} OBJECT ${umbrella_cpp})
    target_link_libraries(spsarl_umbrella_${layer} PRIVATE spsarl::${layer} spsarl_flags)
  endif()
endforeach()

# Not in sanitizer builds: their static libraries need the sanitizer runtime, which a consumer
# built with plain flags does not link (the release build tests the package).
if(SPSARL_SANITIZE OR SPSARL_FUZZ)
  return()
endif()
set(spsarl_package_env ${SPSARL_MPI_ENV} "SPSARL_CMAKE=${CMAKE_COMMAND}" "SPSARL_MPIEXEC=${MPIEXEC_EXECUTABLE}"
    "SPSARL_CXX=${CMAKE_CXX_COMPILER}" "SPSARL_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
foreach(case custom_env core_consumer subdirectory)
  add_test(NAME package.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/${case}.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/package_${case})
  set_tests_properties(package.${case} PROPERTIES LABELS package TIMEOUT 900
                       ENVIRONMENT "${spsarl_package_env}")
endforeach()

# Each case configures and builds a project of its own: label `long` (tests/app/tests.cmake).
set_property(TEST package.core_consumer package.subdirectory package.custom_env APPEND PROPERTY LABELS long)
