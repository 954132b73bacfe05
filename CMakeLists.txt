# egompc: nonlinear MPC solved by Kriging-based global optimization (EGO), and views of how it works.
cmake_minimum_required(VERSION 3.25)
project(egompc VERSION 0.1.0 LANGUAGES CXX)

option(EGOMPC_BUILD_TESTS "Build the GoogleTest suite and register it with CTest" ON)
option(EGOMPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EGOMPC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(EGOMPC_NATIVE "Optimize Release builds for this machine's CPU (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt 2.7 REQUIRED)   # Debian's libnlopt-dev: the reference solvers' local search

# Flags shared by every target of ours (not by the third-party code we compile).
add_library(egompc_flags INTERFACE)
target_compile_options(egompc_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${EGOMPC_WARNINGS_AS_ERRORS}>:-Werror>
  $<$<CONFIG:Release>:-O3>
  $<$<AND:$<CONFIG:Release>,$<BOOL:${EGOMPC_NATIVE}>>:-march=native>
  # GCC 12 warns inside its own AVX-512 intrinsic headers under -march=native (GCC PR 105593).
  $<$<AND:$<CONFIG:Release>,$<BOOL:${EGOMPC_NATIVE}>,$<CXX_COMPILER_ID:GNU>>:-Wno-maybe-uninitialized>)
if(EGOMPC_SANITIZE)
  target_compile_options(egompc_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(egompc_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(app)

if(EGOMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
