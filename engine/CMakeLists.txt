# egompc_engine: numerics and simulation, no graphics dependency. Grouped by concept:
#   gp/   Kriging, expected improvement, designs        opt/  ARS, EGO, the other solvers, boxes
#   mpc/  models, costs, zones, problems, the loop, traces and scenes
#   io/   JSON, errors, the random generator, statistics
#   experiment/  sweep specs: the runs of an experiment, their ids and shards
add_library(egompc_engine STATIC
  experiment/sweep.cpp
  gp/expected_improvement.cpp
  gp/kernels.cpp
  gp/kernels_baseline.cpp
  gp/kriging.cpp
  gp/latin_hypercube.cpp
  io/files.cpp
  io/json_io.cpp
  io/options.cpp
  mpc/cost.cpp
  mpc/geodesic.cpp
  mpc/model.cpp
  mpc/problem.cpp
  mpc/scene.cpp
  mpc/simulate.cpp
  mpc/trace.cpp
  mpc/yardstick.cpp
  mpc/zones.cpp
  opt/adaptive_random_search.cpp
  opt/bounded_bfgs.cpp
  opt/box.cpp
  opt/ego.cpp
  opt/nlopt_search.cpp
  opt/baseline_solvers.cpp
  opt/reference_solvers.cpp
  opt/test_problems.cpp
)
add_library(egompc::engine ALIAS egompc_engine)
set_target_properties(egompc_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME egompc_engine)
target_include_directories(egompc_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/egompc>)
target_link_libraries(egompc_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                    PRIVATE $<BUILD_INTERFACE:egompc_flags> NLopt::nlopt)
target_compile_features(egompc_engine PUBLIC cxx_std_20)
# What made a trace: the version and, from a checkout, the commit (engine/mpc/trace.cpp only).
set_source_files_properties(mpc/trace.cpp PROPERTIES COMPILE_DEFINITIONS "EGOMPC_VERSION=\"${PROJECT_VERSION}\""
  INCLUDE_DIRECTORIES ${PROJECT_BINARY_DIR}/generated OBJECT_DEPENDS ${PROJECT_BINARY_DIR}/generated/egompc_commit.hpp)
add_dependencies(egompc_engine egompc_commit)

# The Kriging kernels, three copies (gp/kernels.hpp says why). They use no library templates, so
# none of their code is merged with code built for another instruction set.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v4 EGOMPC_HAVE_X86_64_V4)
set_source_files_properties(gp/kernels_baseline.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND EGOMPC_HAVE_X86_64_V4)
  target_sources(egompc_engine PRIVATE gp/kernels_v3.cpp gp/kernels_v4.cpp)
  set_source_files_properties(gp/kernels.cpp PROPERTIES COMPILE_DEFINITIONS EGOMPC_KERNELS_X86_64)
  set_source_files_properties(gp/kernels_v3.cpp PROPERTIES COMPILE_OPTIONS
    "-march=x86-64-v3;-mtune=generic;-fno-math-errno")
  # GCC 12 warns inside its own AVX-512 intrinsic headers (GCC PR 105593).
  set_source_files_properties(gp/kernels_v4.cpp PROPERTIES COMPILE_OPTIONS
    "-march=x86-64-v4;-mtune=generic;-fno-math-errno;-Wno-maybe-uninitialized")
endif()
# Under the sanitizers (the asan preset's -O1) the kernels and the numerics that call them are
# built at -O2: at -O1 their small vector helpers are not inlined, and the sanitized engine tests
# spent most of their time there (twice as long as at -O2, which checks the same accesses).
# Appended after the kernels' own options, so the later -O2 wins.
if(EGOMPC_SANITIZE)
  set_property(SOURCE gp/kernels_baseline.cpp gp/kernels_v3.cpp gp/kernels_v4.cpp gp/kriging.cpp
               gp/expected_improvement.cpp mpc/cost.cpp mpc/model.cpp mpc/zones.cpp mpc/geodesic.cpp mpc/problem.cpp
               opt/adaptive_random_search.cpp opt/bounded_bfgs.cpp opt/ego.cpp opt/baseline_solvers.cpp
               opt/reference_solvers.cpp APPEND PROPERTY COMPILE_OPTIONS -O2)
endif()
