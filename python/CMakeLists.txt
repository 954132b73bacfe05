# The Python module (pybind11, Debian's pybind11-dev and python3-dev): `import egompc` from
# build/<preset>/python (PYTHONPATH) or from an installed prefix.
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG REQUIRED)
pybind11_add_module(_egompc MODULE src/module.cpp)
target_link_libraries(_egompc PRIVATE egompc_render $<BUILD_INTERFACE:egompc_flags>)
set_target_properties(_egompc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/egompc)
# The static libraries go into a shared module.
set_target_properties(egompc_engine egompc_render egompc_imgui_opengl3 PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(egompc/${f} ${PROJECT_BINARY_DIR}/python/egompc/${f} COPYONLY)
endforeach()

# Installed beside Debian's own modules' layout: PREFIX/lib/python3/dist-packages/egompc.
set(EGOMPC_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE PATH "where the egompc package is installed")
install(TARGETS _egompc LIBRARY DESTINATION ${EGOMPC_PYTHON_INSTALL_DIR}/egompc)
install(FILES egompc/__init__.py egompc/__init__.pyi egompc/py.typed DESTINATION ${EGOMPC_PYTHON_INSTALL_DIR}/egompc)

if(EGOMPC_BUILD_TESTS)
  add_test(NAME Python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;EGOMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};EGOMPC_BINARY=$<TARGET_FILE:egompc>;EGOMPC_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()
