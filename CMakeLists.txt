# pinneck's compiled core (pinneck._core): C++17 on Pinocchio's C++ API from the `pin` wheel,
# bound with nanobind, built by scikit-build-core (pyproject.toml). Optional: without a C++
# compiler, with PINNECK_CORE=OFF (environment variable, see pyproject.toml), or when a
# dependency is missing, the package installs without it and runs on its Python twin.
cmake_minimum_required(VERSION 3.18)
project(pinneck_core LANGUAGES NONE)

option(PINNECK_CORE "Build the compiled core" ON)

function(skip_core why)
  message(WARNING "pinneck: not building the compiled core (${why}); pinneck will run on "
                  "its Python implementation (slower)")
endfunction()

if(NOT PINNECK_CORE)
  skip_core("PINNECK_CORE=OFF")
  return()
endif()

include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  skip_core("no C++ compiler found")
  return()
endif()
enable_language(CXX)
find_program(NICE nice)
if(NICE)  # the build shares the machine: compile at low priority
  set_property(GLOBAL PROPERTY RULE_LAUNCH_COMPILE "${NICE}")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.11 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  skip_core("no Python development headers")
  return()
endif()

# Pinocchio, Eigen and Boost from the cmeel prefix of the pin / cmeel-eigen wheels.
execute_process(COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
                OUTPUT_VARIABLE CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE CMEEL_RESULT)
if(NOT CMEEL_RESULT EQUAL 0)
  skip_core("cmeel (from the pin wheel) not importable")
  return()
endif()
list(PREPEND CMAKE_PREFIX_PATH "${CMEEL_PREFIX}")
find_package(Eigen3 3.3 CONFIG QUIET)
find_package(Boost CONFIG QUIET COMPONENTS serialization)
set(PINOCCHIO_CMAKE_DIR "${CMEEL_PREFIX}/lib/cmake/pinocchio")
if(NOT Eigen3_FOUND OR NOT Boost_FOUND OR NOT EXISTS "${PINOCCHIO_CMAKE_DIR}/pinocchioTargets.cmake")
  skip_core("Pinocchio's, Eigen's or Boost's CMake config not found under ${CMEEL_PREFIX}")
  return()
endif()
# The wheel's pinocchioConfig.cmake also looks for urdfdom_headers, OpenMP and coal, which
# the core does not use (and the wheels do not all ship): take its version file and its
# imported targets directly. pinocchio::pinocchio_default needs Eigen and Boost only.
set(PACKAGE_FIND_VERSION 0)
include("${PINOCCHIO_CMAKE_DIR}/pinocchioConfigVersion.cmake")
set(pinocchio_VERSION "${PACKAGE_VERSION}")
if(NOT TARGET coal::coal)  # named by the targets' collision flags only; same include prefix
  add_library(coal::coal INTERFACE IMPORTED)
endif()
include("${PINOCCHIO_CMAKE_DIR}/pinocchioTargets.cmake")
message(STATUS "pinneck: compiled core against Pinocchio ${pinocchio_VERSION} (${CMEEL_PREFIX})")

execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE NB_RESULT)
if(NOT NB_RESULT EQUAL 0)
  skip_core("nanobind not found")
  return()
endif()
find_package(nanobind CONFIG REQUIRED)

# The pinocchio_default library already holds the double-precision algorithms
# (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION), so the core's files do not instantiate them.
# The integrators (cvbdf.hpp with cvode_parts.hpp, bdf.hpp, driver.hpp; linear_ode.hpp for
# their tests) are header-only, compiled in bindings.cpp.
# No -march=native: Eigen's alignment must match the wheel's library.
nanobind_add_module(_core NB_STATIC src/core/bindings.cpp src/core/neck_core.cpp
                    src/core/jacobian.cpp src/core/channels.cpp src/core/motion.cpp
                    src/core/csv.cpp src/core/hic.cpp)
target_link_libraries(_core PRIVATE pinocchio::pinocchio_default Eigen3::Eigen)
target_compile_definitions(_core PRIVATE PINNECK_PINOCCHIO_VERSION="${pinocchio_VERSION}")
target_compile_options(_core PRIVATE -O3)
# Find the wheel's libpinocchio_default at run time: site-packages/pinneck/_core.so ->
# site-packages/cmeel.prefix/lib.
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN/../cmeel.prefix/lib")
install(TARGETS _core LIBRARY DESTINATION pinneck)
