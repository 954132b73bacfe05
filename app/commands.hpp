// Each `egompc` command is one function taking the arguments after its name; it returns the
// process exit code and throws InputError (exit 2) for bad input.
#pragma once

#include <string>

namespace egompc::app {

int bench_command(int argc, char** argv, int first);
int run_command(int argc, char** argv, int first);
int render_command(int argc, char** argv, int first);
int figures_command(int argc, char** argv, int first);
int gui_command(int argc, char** argv, int first);
int sweep_command(int argc, char** argv, int first);
int options_command(int argc, char** argv, int first);

// bench's subcommands that live in files of their own.
int bench_memory(int argc, char** argv, int first);
// "machine: CPU (family F, model M), N CPUs, Kriging kernels COPY", printed under every benchmark.
std::string machine_line();

}  // namespace egompc::app
