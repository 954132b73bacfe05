# egompc's examples: users' programs, built against the installed package and nothing else.
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=/your/prefix && cmake --build build/examples
cmake_minimum_required(VERSION 3.25)
project(egompc_examples LANGUAGES CXX)

find_package(egompc 0.4 REQUIRED)

add_executable(hello hello/main.cpp)                    # the README's smallest complete example
target_link_libraries(hello PRIVATE egompc::engine)

add_executable(bicycle_disks bicycle_disks/main.cpp)    # a user's model, rendered to a video
target_link_libraries(bicycle_disks PRIVATE egompc::render)

add_executable(smooth_barrier smooth_barrier/main.cpp)  # a user's cost, compared in one figure
target_link_libraries(smooth_barrier PRIVATE egompc::render)
target_compile_definitions(smooth_barrier PRIVATE EGOMPC_SCENES_DIR="${egompc_SCENES_DIR}")
