find_package(GTest REQUIRED)
include(GoogleTest)

# One test file beside each unit of engine/ (tests/engine/X_test.cpp for engine/X.hpp).
add_executable(egompc_engine_tests
  engine/adaptive_random_search_test.cpp
  engine/ego_test.cpp
  engine/expected_improvement_test.cpp
  engine/json_io_test.cpp
  engine/kriging_test.cpp
  engine/latin_hypercube_test.cpp
)
target_link_libraries(egompc_engine_tests PRIVATE egompc_engine egompc_flags GTest::gtest_main)
gtest_discover_tests(egompc_engine_tests DISCOVERY_TIMEOUT 60)
