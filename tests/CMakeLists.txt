find_package(doctest 2.4 REQUIRED)   # Debian: doctest-dev

add_library(lmp_test_main OBJECT main.cpp)
target_link_libraries(lmp_test_main PUBLIC doctest::doctest)
target_include_directories(lmp_test_main PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(lmp_test_main PRIVATE cxx_std_20)
# Tests that skip part of themselves for a missing optional dependency exit with 77
# (fixtures/skip.hpp): CTest reports them as skipped, and scripts/test fails on any skip.
set(LMP_SKIP_RETURN_CODE 77)

# One executable per folder of the library, so that areas build in parallel and fail apart.
function(lmp_add_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${folder}/test_*.cpp)
  add_executable(lmp_tests_${folder} ${sources})
  target_link_libraries(lmp_tests_${folder} PRIVATE lmp::lmp lmp_warnings lmp_test_main)
  target_include_directories(lmp_tests_${folder} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # One CTest test per folder; doctest reports each failing case and its captured values.
  add_test(NAME "${folder}" COMMAND lmp_tests_${folder})
  set_tests_properties("${folder}" PROPERTIES ENVIRONMENT "${ARGN}" SKIP_RETURN_CODE ${LMP_SKIP_RETURN_CODE})
endfunction()

# Debian's numpy lives with Debian's python; prefer it over any other python3 on PATH.
find_program(LMP_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(LMP_DEBIAN_PYTHON python3)
lmp_add_test_folder(space)
lmp_add_test_folder(terrain)
lmp_add_test_folder(io "LMP_PYTHON=${LMP_DEBIAN_PYTHON}")
lmp_add_test_folder(nn)
lmp_add_test_folder(eval)
lmp_add_test_folder(nearest)
lmp_add_test_folder(planner)
lmp_add_test_folder(model)
lmp_add_test_folder(sim)
lmp_add_test_folder(data)
lmp_add_test_folder(viz)
lmp_add_test_folder(experiment)
add_subdirectory(fuzz)

# The MuJoCo rover and the cross-check of the diffdrive simulator, only where MuJoCo is
# (scripts/setup installs it).
find_package(mujoco QUIET)
if(mujoco_FOUND)
  add_executable(lmp_tests_mujoco sim/rover_test.cpp sim/rover_collection_test.cpp sim/diffdrive_mujoco_test.cpp)
  target_link_libraries(lmp_tests_mujoco PRIVATE lmp::lmp lmp_warnings lmp_test_main mujoco::mujoco)
  add_test(NAME "sim: MuJoCo rover and diffdrive cross-check" COMMAND lmp_tests_mujoco --test-case-exclude=rover\ easy*)
  # 400 simulated motions: a test of its own, to run beside the others.
  add_test(NAME "sim: the rover succeeds on easy ground" COMMAND lmp_tests_mujoco --test-case=rover\ easy*)
else()
  # Without MuJoCo the test is still listed, as skipped, so that a build that lost it shows.
  add_test(NAME "sim: MuJoCo rover and diffdrive cross-check"
           COMMAND bash -c "echo 'MuJoCo not found (Debian: libmujoco-dev): not built'; exit ${LMP_SKIP_RETURN_CODE}")
endif()
set_tests_properties("sim: MuJoCo rover and diffdrive cross-check" PROPERTIES SKIP_RETURN_CODE ${LMP_SKIP_RETURN_CODE})
add_executable(lmp_tests_no_allocation nn/no_allocation.cpp)
target_link_libraries(lmp_tests_no_allocation PRIVATE lmp::lmp lmp_warnings)
add_test(NAME "nn: evaluations allocate nothing" COMMAND lmp_tests_no_allocation)
add_executable(lmp_tests_memory_per_node planner/memory_per_node.cpp)
target_link_libraries(lmp_tests_memory_per_node PRIVATE lmp::lmp lmp_warnings)
target_include_directories(lmp_tests_memory_per_node PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME "planner: memory per tree node stays bounded" COMMAND lmp_tests_memory_per_node)

# The library's layers only point down (the order is in check_layers.py and the README).
add_test(NAME "layers: includes only point down"
         COMMAND ${LMP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${PROJECT_SOURCE_DIR}/include)

# The vector kernels compile unoptimised too (a user's Debug build), warnings as errors.
add_test(NAME "terrain, nn: the AVX-512 kernels compile at -O0"
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -O0 -fsyntax-only -Wall -Wextra -Wpedantic -Wshadow -Werror
                 -I${PROJECT_SOURCE_DIR}/include -isystem ${EIGEN3_INCLUDE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/terrain/unoptimised_kernels.cpp)

# A stack of layers whose shapes do not chain must fail to compile, with a readable message.
add_test(NAME "nn: mismatched layers do not compile"
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                 -I${EIGEN3_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/nn/mismatched_sequential.cpp)
set_tests_properties("nn: mismatched layers do not compile" PROPERTIES
                     PASS_REGULAR_EXPRESSION "output shape differs from the next layer's input shape")

if(TARGET lmp_cli)
  # In parts, which run side by side. The README's figures of the shipped models come from
  # full-data runs that take over 20 minutes under the sanitizers, so they run in the plain build
  # only; parts 1 and 2 run the same commands on small data.
  set(cli_parts 1 2)
  if(NOT LMP_SANITIZE)
    list(APPEND cli_parts figures)
  endif()
  foreach(part IN LISTS cli_parts)
    add_test(NAME "tools: lmp command line, part ${part}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_cli.sh
                                                          $<TARGET_FILE:lmp_cli> ${LMP_DEBIAN_PYTHON} ${part})
    set_tests_properties("tools: lmp command line, part ${part}" PROPERTIES SKIP_RETURN_CODE ${LMP_SKIP_RETURN_CODE})
  endforeach()
  # lmp predict against PyTorch (Debian python3-torch, installed by scripts/setup).
  add_test(NAME "nn: agreement with PyTorch"
           COMMAND ${LMP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nn/torch_agreement.py $<TARGET_FILE:lmp_cli>)
  # The authors' published Keras model (beside the project, in ../shared: its repository states
  # no license, so lmp does not ship it), converted by python/keras_to_lmp.py (python3-h5py).
  set(LMP_PUBLISHED_MODEL ${PROJECT_SOURCE_DIR}/../shared/paper/models/thymio.h5 CACHE FILEPATH
      "The published Thymio Keras model, for the conversion test")
  add_test(NAME "nn: the published Keras model converts exactly"
           COMMAND ${LMP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nn/keras_conversion.py $<TARGET_FILE:lmp_cli>
                   ${LMP_PUBLISHED_MODEL})
  set_tests_properties("nn: the published Keras model converts exactly" PROPERTIES SKIP_RETURN_CODE ${LMP_SKIP_RETURN_CODE})
endif()

# The Python module (pytest, Debian python3-pytest): every binding, and bad input as exceptions.
if(TARGET lmp_python AND TARGET lmp_cli)
  add_test(NAME "python: the lmp module"
           COMMAND ${LMP_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties("python: the lmp module" PROPERTIES
                       ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:lmp_python>;LMP_SOURCE_DIR=${PROJECT_SOURCE_DIR};LMP_CLI=$<TARGET_FILE:lmp_cli>")
endif()

# The OMPL bridge (include/lmp/ompl/), where Debian's libompl-dev is found.
if(TARGET lmp_ompl)
  add_executable(lmp_tests_ompl ompl/test_ompl_bridge.cpp)
  target_link_libraries(lmp_tests_ompl PRIVATE lmp::ompl lmp_warnings lmp_test_main)
  target_include_directories(lmp_tests_ompl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(lmp_tests_ompl PRIVATE LMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME "ompl: OMPL's planners with lmp's models" COMMAND lmp_tests_ompl)
  # Under LeakSanitizer: OMPL's control::SST leaks the nodes it prunes (lsan.supp says why).
  set_tests_properties("ompl: OMPL's planners with lmp's models" PROPERTIES ENVIRONMENT
                       "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/ompl/lsan.supp:fast_unwind_on_malloc=0")
endif()

# Packaging: a consumer finds an installed lmp with find_package, another adds the source tree.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/packaging/prefix)
add_test(NAME "packaging: install" COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix})
set_tests_properties("packaging: install" PROPERTIES FIXTURES_SETUP lmp_installed)
add_test(NAME "packaging: find_package consumer"
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/find_package
                 ${CMAKE_CURRENT_BINARY_DIR}/packaging/find_package
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 --test-command lmp_consumer)
set_tests_properties("packaging: find_package consumer" PROPERTIES FIXTURES_REQUIRED lmp_installed)
add_test(NAME "packaging: add_subdirectory consumer"
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/add_subdirectory
                 ${CMAKE_CURRENT_BINARY_DIR}/packaging/add_subdirectory
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DLMP_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 --test-command lmp_consumer)
