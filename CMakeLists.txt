cmake_minimum_required(VERSION 3.25)

# The version lives in include/lmp/version.hpp only; CMake reads it from there.
file(STRINGS include/lmp/version.hpp lmp_version_lines REGEX "#define LMP_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*LMP_VERSION_${part} ([0-9]+).*" "\\1" lmp_${part} "${lmp_version_lines}")
endforeach()
project(lmp VERSION ${lmp_MAJOR}.${lmp_MINOR}.${lmp_PATCH} LANGUAGES CXX
        DESCRIPTION "Path planning with learned local-motion estimations")

option(LMP_BUILD_TESTS      "Build lmp's tests"                  ${PROJECT_IS_TOP_LEVEL})
option(LMP_BUILD_EXAMPLES   "Build lmp's examples"               ${PROJECT_IS_TOP_LEVEL})
option(LMP_BUILD_BENCHMARKS "Build lmp's benchmarks"             ${PROJECT_IS_TOP_LEVEL})
option(LMP_BUILD_TOOLS      "Build the lmp command line"         ${PROJECT_IS_TOP_LEVEL})
option(LMP_INSTALL          "Generate lmp's install rules"       ${PROJECT_IS_TOP_LEVEL})
option(LMP_ENABLE_ASSERTIONS "Turn on LMP_ASSERT (internal invariants)" OFF)
option(LMP_WERROR           "Treat warnings in lmp's own targets as errors" OFF)
option(LMP_FUZZ            "Build the libFuzzer harnesses (clang; see scripts/fuzz)" OFF)
option(LMP_BUILD_PYTHON     "Build the Python module lmp (pybind11; not in sanitizer builds)" ${PROJECT_IS_TOP_LEVEL})
option(LMP_NATIVE          "Build lmp's own programs for this machine's CPU (-march=native, no FP contraction)" OFF)
set(LMP_SANITIZE "" CACHE STRING "Sanitizers for lmp's own targets, e.g. address,undefined")

include(cmake/lmp_dependencies.cmake)

add_library(lmp INTERFACE)
add_library(lmp::lmp ALIAS lmp)
file(GLOB_RECURSE lmp_headers CONFIGURE_DEPENDS include/lmp/*.hpp)
list(FILTER lmp_headers EXCLUDE REGEX "include/lmp/ompl/")  # needs OMPL: target lmp::ompl below
target_sources(lmp INTERFACE FILE_SET HEADERS BASE_DIRS include FILES ${lmp_headers})
target_compile_features(lmp INTERFACE cxx_std_20)
target_link_libraries(lmp INTERFACE Eigen3::Eigen nanoflann::nanoflann nlohmann_json::nlohmann_json lmp::stb)
if(LMP_ENABLE_ASSERTIONS)
  target_compile_definitions(lmp INTERFACE LMP_ENABLE_ASSERTIONS)
endif()
# lmp models in OMPL's planners (include/lmp/ompl/), where OMPL is found (Debian libompl-dev).
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  add_library(lmp_ompl INTERFACE)
  add_library(lmp::ompl ALIAS lmp_ompl)
  # OMPL_LIBRARIES also names Boost's development libraries, which libompl-dev does not pull
  # in; libompl itself is the first entry and carries its own runtime dependencies.
  list(GET OMPL_LIBRARIES 0 lmp_ompl_library)
  target_include_directories(lmp_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(lmp_ompl INTERFACE lmp ${lmp_ompl_library})
endif()
# Each public header must compile on its own: target all_verify_interface_header_sets.
set_property(TARGET lmp PROPERTY VERIFY_INTERFACE_HEADER_SETS ${PROJECT_IS_TOP_LEVEL})

# Warnings and sanitizers reach lmp's own targets only, never a consumer's.
add_library(lmp_warnings INTERFACE)
target_compile_options(lmp_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow>
  $<$<AND:$<BOOL:${LMP_WERROR}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)
if(LMP_NATIVE)
  # No contraction of a * b + c into FMAs: results stay those of the portable build (datasets
  # keep their checksums); the networks' kernels use FMA instructions explicitly anyway.
  target_compile_options(lmp_warnings INTERFACE -march=native -ffp-contract=off)
  # GCC 12's AVX-512 intrinsics fill don't-care operands with a self-initialised variable
  # (GCC bug 105593), and Eigen's fixed-size products meet -Waggressive-loop-optimizations
  # there: false positives in the system headers, which the portable test build, warning-free
  # under -Werror, still checks for lmp's own code.
  target_compile_options(lmp_warnings INTERFACE
    "$<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-uninitialized;-Wno-maybe-uninitialized;-Wno-aggressive-loop-optimizations>")
endif()
if(LMP_SANITIZE)
  target_compile_options(lmp_warnings INTERFACE -fsanitize=${LMP_SANITIZE}
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(lmp_warnings INTERFACE -fsanitize=${LMP_SANITIZE})
endif()

if(LMP_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(LMP_BUILD_PYTHON AND NOT LMP_SANITIZE)
  add_subdirectory(python)
endif()
if(LMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LMP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LMP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LMP_INSTALL)
  include(cmake/lmp_install.cmake)
endif()
