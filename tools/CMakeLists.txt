add_executable(lmp_cli lmp.cpp plan.cpp)
set_target_properties(lmp_cli PROPERTIES OUTPUT_NAME lmp)
target_link_libraries(lmp_cli PRIVATE lmp::lmp lmp_warnings)
