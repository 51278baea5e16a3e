# The Python package `spsarl` (docs/python.md): one extension module, spsarl._core (the C++
# bindings in this folder), plus the pure-Python modules of spsarl/ and, as spsarl/analysis/, a
# copy of experiments/analysis/*.py (the scripts stay where they are; the package carries them).
#
# Build tree: ${PROJECT_BINARY_DIR}/python is a ready package root (PYTHONPATH=<build>/python).
# Install: component `python`, into SPSARL_PYTHON_INSTALL_DIR under the prefix; the default is
# where Debian's /usr/bin/python3 looks under /usr/local (lib/python3.X/dist-packages).
if(SPSARL_SANITIZE OR SPSARL_FUZZ)
  # A sanitizer build's static libraries need the sanitizer runtime preloaded into python3.
  message(STATUS "spsarl: the Python package is not built in sanitizer or fuzz builds")
  return()
endif()

# Debian's /usr/bin/python3 is the interpreter the package is for (python3-numpy, python3-h5py).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "spsarl: pybind11 or the Python headers not found: the Python package is skipped. "
                 "On Debian 12 install them with: apt-get install -y pybind11-dev python3-pybind11 python3-dev")
  return()
endif()
message(STATUS "spsarl: building the Python package for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(SPSARL_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install --component python` puts the spsarl package, relative to the prefix")

set(package_dir ${PROJECT_BINARY_DIR}/python/spsarl)
pybind11_add_module(spsarl_python MODULE NO_EXTRAS module.cpp env_bindings.cpp policy_bindings.cpp python_env.cpp
                    train_bindings.cpp)
# spsarl::cli for the train command and the MPI session; the run layer for evaluate's θ checks.
target_link_libraries(spsarl_python PRIVATE spsarl::app spsarl::run fmt::fmt spsarl_flags)
target_include_directories(spsarl_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(TARGET spsarl_mujoco)  # the module registers the locomotion tasks, as the spsarl executable does
  target_link_libraries(spsarl_python PRIVATE spsarl::mujoco)
  target_compile_definitions(spsarl_python PRIVATE SPSARL_HAVE_MUJOCO)
endif()
set_target_properties(spsarl_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python files, copied at build time so that an edit reaches the build tree's package.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/spsarl/*.py)
file(GLOB analysis_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/analysis/*.py)
set(copied "")
foreach(src IN LISTS package_sources)
  get_filename_component(name ${src} NAME)
  list(APPEND copied ${package_dir}/${name})
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${package_dir}/${name}
                     DEPENDS ${src} VERBATIM)
endforeach()
foreach(src IN LISTS analysis_sources)
  get_filename_component(name ${src} NAME)
  list(APPEND copied ${package_dir}/analysis/${name})
  add_custom_command(OUTPUT ${package_dir}/analysis/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${src} ${package_dir}/analysis/${name} DEPENDS ${src} VERBATIM)
endforeach()
add_custom_target(spsarl_python_files ALL DEPENDS ${copied})
add_dependencies(spsarl_python spsarl_python_files)
# The build tree's package root is ${PROJECT_BINARY_DIR}/python (tests/python/tests.cmake, which
# registers its tests when the target spsarl_python exists).

install(TARGETS spsarl_python LIBRARY DESTINATION ${SPSARL_PYTHON_INSTALL_DIR}/spsarl COMPONENT python)
install(FILES ${package_sources} DESTINATION ${SPSARL_PYTHON_INSTALL_DIR}/spsarl COMPONENT python)
install(FILES ${analysis_sources} DESTINATION ${SPSARL_PYTHON_INSTALL_DIR}/spsarl/analysis COMPONENT python)
