find_package(GTest REQUIRED)
include(GoogleTest)

# One test file beside each unit of engine/ (tests/engine/gp/X_test.cpp for engine/gp/X.hpp).
add_executable(egompc_engine_tests
  engine/experiment/sweep_test.cpp
  engine/gp/expected_improvement_test.cpp
  engine/gp/fixed_order_test.cpp
  engine/gp/kernels_test.cpp
  engine/gp/kriging_test.cpp
  engine/gp/latin_hypercube_test.cpp
  engine/gp/vector_math_test.cpp
  engine/io/files_test.cpp
  engine/io/json_io_test.cpp
  engine/io/rng_test.cpp
  engine/mpc/cost_test.cpp
  engine/mpc/geodesic_test.cpp
  engine/mpc/model_test.cpp
  engine/mpc/problem_test.cpp
  engine/mpc/scene_test.cpp
  engine/mpc/simulate_test.cpp
  engine/mpc/trace_test.cpp
  engine/mpc/yardstick_test.cpp
  engine/mpc/zones_test.cpp
  engine/opt/adaptive_random_search_test.cpp
  engine/opt/baseline_solvers_test.cpp
  engine/opt/ego_test.cpp
  engine/opt/test_problems_test.cpp
)
target_link_libraries(egompc_engine_tests PRIVATE egompc_engine egompc_flags GTest::gtest_main)
target_compile_definitions(egompc_engine_tests PRIVATE EGOMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(egompc_engine_tests DISCOVERY_TIMEOUT 60)
# The numerical tests again with each narrower kernel copy forced (the rest of the suite runs
# the widest the CPU has): the AVX2 and SSE2 copies build their eight lanes from native vectors
# (engine/gp/vector_math.hpp), and must give what the AVX-512 one gives. A copy the CPU cannot
# run falls back to the widest.
foreach(copy baseline x86-64-v3)
  add_test(NAME Engine.NumericsWithTheKernelCopy.${copy}
           COMMAND egompc_engine_tests --gtest_brief=1
                   --gtest_filter=Kernels*:FixedOrder*:VectorMath*:Kriging*:ExpectedImprovement*:Ego*:AdaptiveRandomSearch*)
  set_tests_properties(Engine.NumericsWithTheKernelCopy.${copy} PROPERTIES ENVIRONMENT EGOMPC_KERNELS=${copy})
endforeach()

add_executable(egompc_render_tests render/render_test.cpp)
target_link_libraries(egompc_render_tests PRIVATE egompc_render egompc_flags GTest::gtest_main)
target_compile_definitions(egompc_render_tests PRIVATE EGOMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(egompc_render_tests DISCOVERY_TIMEOUT 60)

# The egompc command, run as a user runs it.
# The window's field list and script checker, without a window.
add_executable(egompc_gui_fields_tests app/gui_fields_test.cpp ${PROJECT_SOURCE_DIR}/app/gui_fields.cpp
                                       ${PROJECT_SOURCE_DIR}/app/gui_script.cpp)
target_link_libraries(egompc_gui_fields_tests PRIVATE egompc_render egompc_flags GTest::gtest_main)
target_include_directories(egompc_gui_fields_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(egompc_gui_fields_tests DISCOVERY_TIMEOUT 60)

add_executable(egompc_cli_tests app/cli_test.cpp app/cli_hardening_test.cpp app/quality_test.cpp)
target_link_libraries(egompc_cli_tests PRIVATE egompc_flags nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(egompc_cli_tests PRIVATE EGOMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    EGOMPC_BINARY="$<TARGET_FILE:egompc>")
target_include_directories(egompc_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(egompc_cli_tests egompc)
gtest_discover_tests(egompc_cli_tests DISCOVERY_TIMEOUT 60)

# The interactive window under Xvfb.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_executable(egompc_gui_tests app/gui_test.cpp)
target_link_libraries(egompc_gui_tests PRIVATE egompc_flags nlohmann_json::nlohmann_json PkgConfig::STB GTest::gtest_main)
target_compile_definitions(egompc_gui_tests PRIVATE EGOMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    EGOMPC_BINARY="$<TARGET_FILE:egompc>")
target_include_directories(egompc_gui_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(egompc_gui_tests egompc)
# Under the sanitizers the window is checked for memory errors but not for leaks: Mesa's GLX
# driver, unloaded at exit, leaves allocations whose stacks can no longer name it (so
# tests/lsan.supp cannot match them).
if(EGOMPC_SANITIZE)
  gtest_discover_tests(egompc_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 400
                       ENVIRONMENT "LSAN_OPTIONS=detect_leaks=0")
else()
  gtest_discover_tests(egompc_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 400)
endif()

# Google Benchmark timings of the hot kernels (not a test: run build/release/tests/egompc_kernels_bench).
find_package(benchmark REQUIRED)
add_executable(egompc_kernels_bench benchmarks/kernels_bench.cpp)
target_link_libraries(egompc_kernels_bench PRIVATE egompc_engine egompc_flags benchmark::benchmark)

# The kernel copies built for wider instruction sets share no code with the rest (engine/gp/kernels.hpp).
add_test(NAME Build.KernelCopiesShareNoSymbolsWithTheRestOfTheLibrary
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_kernel_symbols.sh $<TARGET_FILE:egompc_engine>)

# The same traces from the portable build, as on an old CPU, and from a -march=native build of
# the same source (scripts/check_identity.sh builds the second tree).
add_test(NAME Build.NativeAndPortableBuildsGiveTheSameTraces
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_identity.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Build.NativeAndPortableBuildsGiveTheSameTraces PROPERTIES TIMEOUT 1500)

# The examples, built against the installed package out of tree and run (scripts/test_examples.sh).
add_test(NAME Examples.BuildAgainstTheInstalledPackageAndRun
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test_examples.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Examples.BuildAgainstTheInstalledPackageAndRun PROPERTIES TIMEOUT 900)

# Sweeps sharded over existing engines, each checked against the unsharded results: GNU parallel
# on this machine, and a single-node Slurm cluster the test starts by hand (needs root).
add_test(NAME Sweep.GnuParallelShardsMergeToTheUnshardedResults
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test_sweep_parallel.sh ${PROJECT_BINARY_DIR})
add_test(NAME Sweep.SlurmJobArrayAndMergeJobGiveTheUnshardedResults
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test_sweep_slurm.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Sweep.GnuParallelShardsMergeToTheUnshardedResults Sweep.SlurmJobArrayAndMergeJobGiveTheUnshardedResults
                     PROPERTIES TIMEOUT 600)
# The sweep scripts given random hostile file names (quotes, '$(...)', a leading '-', ...).
add_test(NAME Fuzz.SweepScriptsTakeAnyFileName
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/fuzz_sweep_scripts.py ${PROJECT_BINARY_DIR} --names 12 --seed 1)
set_tests_properties(Fuzz.SweepScriptsTakeAnyFileName PROPERTIES TIMEOUT 600)

# The study's files (tuning documents, bench quality's rows) mutated, through the real command.
add_test(NAME Fuzz.StudyFilesAreReadOrRefusedAsBadInput
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/fuzz_study_files.py ${PROJECT_BINARY_DIR} --cases 300 --seed 1)
set_tests_properties(Fuzz.StudyFilesAreReadOrRefusedAsBadInput PROPERTIES TIMEOUT 600)

# The readers under mutation (tests/fuzz/fuzz_readers.cpp): a short smoke run here; the asan preset
# runs it under AddressSanitizer and UBSan, and the README gives the longer command.
add_executable(egompc_fuzz fuzz/fuzz_readers.cpp ${PROJECT_SOURCE_DIR}/app/gui_script.cpp ${PROJECT_SOURCE_DIR}/app/gui_fields.cpp)
target_include_directories(egompc_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(egompc_fuzz PRIVATE egompc_render egompc_flags)
file(GLOB EGOMPC_FUZZ_CORPUS ${PROJECT_SOURCE_DIR}/scenes/*.json ${PROJECT_SOURCE_DIR}/tests/data/traces/*.json
     ${PROJECT_SOURCE_DIR}/tests/data/traces/*.jsonl ${PROJECT_SOURCE_DIR}/scenes/sweeps/*.json
     ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/*.json)
add_test(NAME Fuzz.ReadersRejectMutatedInputsOnlyAsBadInput
         COMMAND egompc_fuzz --iterations 20000 --seed 1 --save ${PROJECT_BINARY_DIR} ${EGOMPC_FUZZ_CORPUS})
set_tests_properties(Fuzz.ReadersRejectMutatedInputsOnlyAsBadInput PROPERTIES TIMEOUT 600)
