# Small programs for users to read and copy; CTest runs each with a small budget and checks what
# it prints.
function(lmp_add_example name folder)
  add_executable(lmp_example_${name} ${folder}/main.cpp)
  target_link_libraries(lmp_example_${name} PRIVATE lmp::lmp lmp_warnings)
  if(LMP_BUILD_TESTS)
    add_test(NAME "examples: ${name}" COMMAND lmp_example_${name} ${ARGN})
  endif()
endfunction()

lmp_add_example(terrain_patch 01_terrain_patch)
lmp_add_example(rrt_star_analytic 02_rrt_star_analytic 0.5)
set(lmp_models ${CMAKE_CURRENT_SOURCE_DIR}/../models)  # the shipped, trained networks
lmp_add_example(sst_diffdrive 03_sst_diffdrive 1 ${lmp_models}/diffdrive.safetensors)
lmp_add_example(rrt_star_rover 04_rrt_star_rover 1 ${lmp_models}/rover.safetensors)
if(LMP_BUILD_TESTS)
  set_tests_properties("examples: terrain_patch" PROPERTIES PASS_REGULAR_EXPRESSION "patch at")
  set_tests_properties("examples: rrt_star_analytic" PROPERTIES PASS_REGULAR_EXPRESSION "configuration: .*path of")
  set_tests_properties("examples: sst_diffdrive" PROPERTIES PASS_REGULAR_EXPRESSION "configuration: .*trained weights.*iterations")
  set_tests_properties("examples: rrt_star_rover" PROPERTIES PASS_REGULAR_EXPRESSION "configuration: .*trained weights.*iterations")
endif()
