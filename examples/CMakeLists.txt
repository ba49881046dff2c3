# Small programs for users to read and copy. CTest runs each with an iteration budget known to
# solve (seed 1; the time limit only guards against a hang) and passes it only if it exits with
# 0 and prints the path (expect_output.sh); "no path found" exits with 3.
function(lmp_add_example name folder pattern)
  add_executable(lmp_example_${name} ${folder}/main.cpp)
  target_link_libraries(lmp_example_${name} PRIVATE lmp::lmp lmp_warnings)
  if(LMP_BUILD_TESTS)
    add_test(NAME "examples: ${name}"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.sh "${pattern}" $<TARGET_FILE:lmp_example_${name}> ${ARGN})
  endif()
endfunction()

lmp_add_example(terrain_patch 01_terrain_patch "^heights -?[0-9.]+ \\.\\. [0-9.]+ m relative to the robot$")
lmp_add_example(rrt_star_analytic 02_rrt_star_analytic "^path of [0-9]+ motions: success probability 0\\.[0-9]+" 600 3000)
set(lmp_models ${CMAKE_CURRENT_SOURCE_DIR}/../models)  # the shipped, trained networks
lmp_add_example(sst_diffdrive 03_sst_diffdrive "^path of [0-9]+ controls: success probability 0\\.9"
                600 ${lmp_models}/diffdrive.safetensors 10000)
lmp_add_example(rrt_star_rover 04_rrt_star_rover "^path of [0-9]+ motions: success probability 0\\.[0-9]+"
                600 ${lmp_models}/rover.safetensors 1000)
# A robot defined entirely in the example: collects, trains, plans, writes its plan file and runs
# an experiment. Its dataset goes to a fresh directory each run.
lmp_add_example(custom_robot 05_custom_robot "^experiment: [0-9]+ of 16 pairs solved"
                ${CMAKE_CURRENT_BINARY_DIR}/custom_robot 12000 10000)
if(LMP_BUILD_TESTS)
  add_test(NAME "examples: custom_robot, fresh directory"
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/custom_robot)
  set_tests_properties("examples: custom_robot, fresh directory" PROPERTIES FIXTURES_SETUP custom_robot_dir)
  set_tests_properties("examples: custom_robot" PROPERTIES FIXTURES_REQUIRED custom_robot_dir)
endif()
