# Finds lmp's dependencies; shared by lmp's own build and by the installed lmpConfig.cmake.
include(CMakeFindDependencyMacro)
macro(lmp_find_dependency)
  if(CMAKE_FIND_PACKAGE_NAME STREQUAL "lmp")   # inside find_package(lmp): forward QUIET/REQUIRED
    find_dependency(${ARGV})
  else()
    find_package(${ARGV} REQUIRED)
  endif()
endmacro()

if(NOT TARGET Eigen3::Eigen)
  lmp_find_dependency(Eigen3 3.4 NO_MODULE)      # Debian: libeigen3-dev
endif()
if(NOT TARGET nanoflann::nanoflann)
  lmp_find_dependency(nanoflann 1.4 CONFIG)      # Debian: libnanoflann-dev
endif()
if(NOT TARGET nlohmann_json::nlohmann_json)
  lmp_find_dependency(nlohmann_json 3.10 CONFIG) # Debian: nlohmann-json3-dev (safetensors headers)
endif()
# stb ships no CMake package. lmp compiles the few stb functions it uses into the including
# translation unit as static functions (lmp/detail/stb.hpp), so it needs the headers only.
if(NOT TARGET lmp::stb)
  find_path(LMP_STB_INCLUDE_DIR stb/stb_image.h)
  if(NOT LMP_STB_INCLUDE_DIR)
    message(FATAL_ERROR "lmp needs stb's headers (<stb/stb_image.h>); on Debian: apt-get install libstb-dev")
  endif()
  add_library(lmp::stb INTERFACE IMPORTED GLOBAL)
  set_target_properties(lmp::stb PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${LMP_STB_INCLUDE_DIR}")
endif()
