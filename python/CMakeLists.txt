# The Python module lmp, for Debian's python3 (pybind11-dev, python3-pybind11: scripts/setup).
# Build it, then: PYTHONPATH=build/test/python python3 -c "import lmp"
find_program(LMP_MODULE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(PYTHON_EXECUTABLE ${LMP_MODULE_PYTHON} CACHE FILEPATH "The interpreter the lmp module is built for")
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "lmp: pybind11 not found (apt-get install pybind11-dev python3-pybind11): no Python module")
  return()
endif()
pybind11_add_module(lmp_python lmp_module.cpp)
set_target_properties(lmp_python PROPERTIES OUTPUT_NAME lmp)
target_link_libraries(lmp_python PRIVATE lmp::lmp lmp_warnings)
find_package(mujoco QUIET)  # lmp.simulate_rover
if(mujoco_FOUND)
  target_link_libraries(lmp_python PRIVATE mujoco::mujoco)
  target_compile_definitions(lmp_python PRIVATE LMP_HAVE_MUJOCO)
endif()
set(LMP_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
