add_executable(egompc main.cpp bench.cpp bench_baselines.cpp bench_memory.cpp cli.cpp crossover.cpp experiments.cpp figures.cpp gui.cpp gui_context.cpp gui_fields.cpp gui_panels.cpp gui_script.cpp interrupt.cpp options_cmd.cpp quality.cpp render_cmd.cpp run.cpp run_job.cpp sweep_cmd.cpp sweep_report.cpp sweep_runner.cpp table.cpp tune.cpp video_export.cpp)
target_include_directories(egompc PRIVATE ${PROJECT_SOURCE_DIR})
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)   # Debian's libglfw3-dev (3.3, X11)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)      # Debian's libstb-dev: bench render times stb_image_write beside libpng
target_include_directories(egompc PRIVATE /usr/include/imgui)
target_link_libraries(egompc PRIVATE egompc_engine egompc_render egompc_flags PkgConfig::GLFW PkgConfig::STB Threads::Threads)
