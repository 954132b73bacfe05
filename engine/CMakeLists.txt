# egompc_engine: numerics and simulation, no graphics dependency.
add_library(egompc_engine STATIC
  adaptive_random_search.cpp
  bounded_bfgs.cpp
  box.cpp
  dynamics.cpp
  horizon_cost.cpp
  test_problems.cpp
  zones.cpp
  ego.cpp
  expected_improvement.cpp
  json_io.cpp
  kriging.cpp
  latin_hypercube.cpp
  reference_solvers.cpp
  scene.cpp
  simulate.cpp
  trace.cpp
)
target_include_directories(egompc_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egompc_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE egompc_flags NLopt::nlopt)
target_compile_options(egompc_engine PUBLIC $<$<CONFIG:Release>:-DNDEBUG>)
