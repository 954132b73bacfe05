# egompc: nonlinear MPC solved by Kriging-based global optimization (EGO), and views of how it works.
cmake_minimum_required(VERSION 3.25)
project(egompc VERSION 0.4.0 LANGUAGES CXX)
include(GNUInstallDirs)

option(EGOMPC_BUILD_TESTS "Build the GoogleTest suite and register it with CTest" ON)
option(EGOMPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EGOMPC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(EGOMPC_BUILD_PYTHON "Build the Python module where pybind11 and Python 3 are found" ON)

# The commit this build comes from, when built from a git checkout (recorded in traces and PNGs):
# written at every build into generated/egompc_commit.hpp (cmake/write_commit.cmake).
add_custom_target(egompc_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${PROJECT_BINARY_DIR}/generated/egompc_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/write_commit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/egompc_commit.hpp
  COMMENT "egompc: recording the git commit")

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

# Flags shared by every target of ours (not by the third-party code we compile), and never by
# the code that links our libraries: none of them changes the ABI. No -march: Eigen's object
# layout and allocator depend on the instruction set a file is compiled for, so a library built
# with -march=native and a program built without it disagree on every Eigen object they share
# (it crashed with "double free or corruption"). No contraction of a*b+c into FMA either, so
# results do not depend on the CPU the build ran on.
add_library(egompc_flags INTERFACE)
# -Wno-psabi: 64-byte vector types are passed only between static functions of one file (vector_math.hpp).
target_compile_options(egompc_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-psabi -ffp-contract=off
  $<$<BOOL:${EGOMPC_WARNINGS_AS_ERRORS}>:-Werror>
  $<$<CONFIG:Release>:-O3>)
# EIGEN_FAST_MATH=0: Eigen's vectorized sqrt of doubles is then IEEE's. With its default (1), an
# AVX-512 build takes an approximate reciprocal square root refined by Newton steps, off by an
# ulp for about half the inputs, and EGO's EI search, which takes sqrt(s^2), chose other points
# than a portable build (found by scripts/check_identity.sh).
target_compile_definitions(egompc_flags INTERFACE $<$<CONFIG:Release>:NDEBUG> EIGEN_FAST_MATH=0)
if(EGOMPC_SANITIZE)
  target_compile_options(egompc_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(egompc_flags INTERFACE -fsanitize=address,undefined)
endif()

if(EGOMPC_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(app)
if(EGOMPC_BUILD_PYTHON)
  # Debian's interpreter, where its numpy and pytest live (a python3 earlier on PATH may lack them).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "egompc: the Python module is not built (pybind11 or Python 3 development files not found)")
  endif()
endif()

# The umbrella headers users include: <egompc/egompc.hpp> (the engine) and <egompc/render.hpp>
# (the offscreen views). Installed headers are <egompc/engine/...> and <egompc/render/...>; the
# spelling of 0.2, <engine/...> and <render/...>, still works for this release.
foreach(h egompc render)
  configure_file(cmake/umbrella_${h}.hpp.in ${PROJECT_BINARY_DIR}/generated/include/egompc/${h}.hpp COPYONLY)
endforeach()

# cmake --install: headers under include/egompc/, the libraries, a CMake package (find_package(egompc)
# gives egompc::engine and egompc::render), pkg-config files for both, the scenes, and the sweep
# scripts for GNU parallel and Slurm (share/egompc/scripts).
include(CMakePackageConfigHelpers)
install(DIRECTORY engine render DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/egompc
        FILES_MATCHING PATTERN "*.hpp" PATTERN "kernels_impl.inc" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/generated/include/egompc/egompc.hpp ${PROJECT_BINARY_DIR}/generated/include/egompc/render.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/egompc)
install(TARGETS egompc_engine egompc_render egompc_imgui_opengl3 EXPORT egompcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS egompc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT egompcTargets NAMESPACE egompc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/egompc)
configure_package_config_file(cmake/egompcConfig.cmake.in ${PROJECT_BINARY_DIR}/egompcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/egompc
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/egompcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/egompcConfig.cmake ${PROJECT_BINARY_DIR}/egompcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/egompc)
file(RELATIVE_PATH EGOMPC_PC_PREFIX_REL "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
foreach(pc engine render)
  configure_file(cmake/egompc-${pc}.pc.in ${PROJECT_BINARY_DIR}/egompc-${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/egompc-${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
install(DIRECTORY scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/egompc)
install(PROGRAMS scripts/sweep_parallel.sh scripts/sweep_slurm.sh scripts/sweep.sbatch scripts/sweep_merge.sbatch
                 scripts/sweep_results_equal.py DESTINATION ${CMAKE_INSTALL_DATADIR}/egompc/scripts)

if(EGOMPC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
