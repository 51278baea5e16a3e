# FindRandom123: the header-only Random123 library (Debian: librandom123-dev), which ships no
# CMake package. Defines Random123_FOUND, Random123_INCLUDE_DIR and the imported target
# Random123::Random123. Installed with spsarl's package so that spsarlConfig.cmake finds it too.
find_path(Random123_INCLUDE_DIR Random123/philox.h)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Random123 REQUIRED_VARS Random123_INCLUDE_DIR)
if(Random123_FOUND AND NOT TARGET Random123::Random123)
  # An imported target's include directory is a system one: Random123's own code is not held
  # to spsarl's warning flags.
  add_library(Random123::Random123 INTERFACE IMPORTED)
  set_target_properties(Random123::Random123 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${Random123_INCLUDE_DIR}")
endif()
mark_as_advanced(Random123_INCLUDE_DIR)
