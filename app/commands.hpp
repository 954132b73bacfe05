// Each `egompc` command is one function taking the arguments after its name; it returns the
// process exit code and throws InputError (exit 2) for bad input.
#pragma once

namespace egompc::app {

int bench_command(int argc, char** argv, int first);
int run_command(int argc, char** argv, int first);
int render_command(int argc, char** argv, int first);
int figures_command(int argc, char** argv, int first);
int gui_command(int argc, char** argv, int first);
int sweep_command(int argc, char** argv, int first);
int options_command(int argc, char** argv, int first);

}  // namespace egompc::app
