add_executable(egompc main.cpp bench.cpp cli.cpp figures.cpp render_cmd.cpp run.cpp table.cpp)
target_include_directories(egompc PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(egompc PRIVATE egompc_engine egompc_render egompc_flags Threads::Threads)
