add_executable(lmp_cli lmp.cpp baseline.cpp collect.cpp door.cpp execute.cpp experiment.cpp learn.cpp plan.cpp)
find_package(Threads REQUIRED)
target_link_libraries(lmp_cli PRIVATE Threads::Threads)
set_target_properties(lmp_cli PROPERTIES OUTPUT_NAME lmp)
target_link_libraries(lmp_cli PRIVATE lmp::lmp lmp_warnings)

# The rover's simulator needs MuJoCo 2.2 (Debian libmujoco-dev, whose CMake files also want
# libqhull-dev); without it lmp collect --setup rover says so.
find_package(mujoco QUIET)
if(mujoco_FOUND)
  target_link_libraries(lmp_cli PRIVATE mujoco::mujoco)
  target_compile_definitions(lmp_cli PRIVATE LMP_HAVE_MUJOCO)
else()
  message(STATUS "lmp: MuJoCo not found (apt-get install libmujoco-dev libqhull-dev); no rover simulator")
endif()
