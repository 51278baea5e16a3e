# The smallest consumer of an installed spsarl: the numeric core only, which must need nothing
# but Eigen and Random123 here (tests/package/core_consumer.sh configures this project with
# every other dependency of spsarl made unfindable). SPSARL_CORE_TARGET is spsarl::core for an
# installed package and the same target when spsarl is added with add_subdirectory.
cmake_minimum_required(VERSION 3.22)
project(spsarl_core_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(SPSARL_SOURCE_DIR)  # add_subdirectory use (tests/package/subdirectory.sh)
  add_subdirectory(${SPSARL_SOURCE_DIR} spsarl)
else()
  find_package(spsarl ${SPSARL_WANT_VERSION} REQUIRED COMPONENTS core)
endif()
foreach(t core check config train baselines runlog checkpoint dist run app cli)
  if(TARGET spsarl::${t})
    message(STATUS "consumer: spsarl::${t} available")
  endif()
endforeach()

add_executable(core_consumer main.cpp)
target_link_libraries(core_consumer PRIVATE spsarl::core)
