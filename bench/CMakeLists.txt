# Benchmarks: Google Benchmark (Debian: libbenchmark-dev), built in Release with -O3 -march=native.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "lmp: Google Benchmark not found (apt-get install libbenchmark-dev); no benchmarks")
  return()
endif()
function(lmp_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lmp::lmp lmp_warnings benchmark::benchmark_main)
  # GCC 12 warns falsely inside its own AVX-512 intrinsics once Eigen's kernels are inlined.
  target_compile_options(${name} PRIVATE -O3 -march=native
                         "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-uninitialized;-Wno-aggressive-loop-optimizations>")
endfunction()
lmp_add_benchmark(bench_terrain)
lmp_add_benchmark(bench_nn)
lmp_add_benchmark(bench_planners)
target_compile_definitions(bench_planners PRIVATE LMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the shipped model and maps
lmp_add_benchmark(bench_sim)

# OMPL as the baseline of bench_planners, built only when found (Debian: libompl-dev).
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  target_include_directories(bench_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  # OMPL_LIBRARIES also names Boost's development libraries, which libompl-dev does not pull
  # in; libompl itself is the first entry and carries its own runtime dependencies.
  list(GET OMPL_LIBRARIES 0 lmp_ompl_library)
  target_link_libraries(bench_planners PRIVATE ${lmp_ompl_library})
  target_compile_definitions(bench_planners PRIVATE LMP_BENCH_OMPL)
  message(STATUS "lmp: bench_planners compares against OMPL ${OMPL_VERSION}")
else()
  message(STATUS "lmp: OMPL not found (apt-get install libompl-dev); bench_planners runs without it")
endif()

# LibTorch as the baseline of bench_nn, built only when found (Debian: libtorch-dev).
find_package(Torch QUIET CONFIG)
if(Torch_FOUND)
  target_link_libraries(bench_nn PRIVATE ${TORCH_LIBRARIES})
  target_compile_definitions(bench_nn PRIVATE LMP_BENCH_LIBTORCH)
  message(STATUS "lmp: bench_nn compares against LibTorch ${Torch_VERSION}")
else()
  message(STATUS "lmp: LibTorch not found (apt-get install libtorch-dev); bench_nn runs without it")
endif()
