# Small programs for users to read and copy; CTest runs each and checks what it prints.
add_executable(lmp_example_terrain_patch 01_terrain_patch/main.cpp)
target_link_libraries(lmp_example_terrain_patch PRIVATE lmp::lmp lmp_warnings)
if(LMP_BUILD_TESTS)
  add_test(NAME "examples: terrain_patch" COMMAND lmp_example_terrain_patch)
  set_tests_properties("examples: terrain_patch" PROPERTIES PASS_REGULAR_EXPRESSION "patch at")
endif()
