# Fuzz harnesses for every reader. Each builds twice: as a libFuzzer target (clang, with
# -DLMP_FUZZ=ON; scripts/fuzz runs them) and as a replay of its corpus folder, which CTest runs
# in every build so that the seeds and every input that once crashed stay regression tests.
foreach(name npy png safetensors plan dataset geometric pair checkpoint)
  add_executable(lmp_fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(lmp_fuzz_replay_${name} PRIVATE lmp::lmp lmp_warnings)
  target_compile_definitions(lmp_fuzz_replay_${name} PRIVATE LMP_FUZZING)  # replay what the fuzzer saw
  add_test(NAME "fuzz: ${name} corpus replay"
           COMMAND lmp_fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(LMP_FUZZ)
    add_executable(lmp_fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(lmp_fuzz_${name} PRIVATE lmp::lmp lmp_warnings)
    target_compile_options(lmp_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(lmp_fuzz_${name} PRIVATE LMP_FUZZING)  # e.g. no PNG CRC checks
    target_link_options(lmp_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
