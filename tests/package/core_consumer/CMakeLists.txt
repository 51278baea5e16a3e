# The smallest consumer of an installed spsarl: the numeric core only, which must need nothing
# but Eigen and Random123 here (tests/package/core_consumer.sh configures this project with
# every other dependency of spsarl made unfindable): `COMPONENTS policy` brings core, rng, env
# and optim with it. The same project is used with add_subdirectory (tests/package/subdirectory.sh).
cmake_minimum_required(VERSION 3.22)
project(spsarl_core_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(SPSARL_SOURCE_DIR)  # add_subdirectory use (tests/package/subdirectory.sh)
  add_subdirectory(${SPSARL_SOURCE_DIR} spsarl)
else()
  find_package(spsarl ${SPSARL_WANT_VERSION} REQUIRED COMPONENTS policy)
endif()
foreach(t core rng env optim policy check config train baselines runlog checkpoint dist run app cli)
  if(TARGET spsarl::${t})
    message(STATUS "consumer: spsarl::${t} available")
  endif()
endforeach()

add_executable(core_consumer main.cpp)
target_link_libraries(core_consumer PRIVATE spsarl::policy)
