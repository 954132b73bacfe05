// Each `egompc` command is one function taking the arguments after its name; it returns the
// process exit code and throws InputError (exit 2) for bad input.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace egompc::app {

int bench_command(int argc, char** argv, int first);
int run_command(int argc, char** argv, int first);
int render_command(int argc, char** argv, int first);
int figures_command(int argc, char** argv, int first);
int gui_command(int argc, char** argv, int first);
int sweep_command(int argc, char** argv, int first);
int options_command(int argc, char** argv, int first);

// A folder of this process in the system's temporary folder, named as temp files are
// (".tmp.NAME.HOST.PID.rXXXXXXXX", created exclusively), so that the next bench removes it if this
// one is killed (remove_stale_temp_files) and two benches side by side never share one; removed
// with this object. An unusable TMPDIR is the user's to fix: InputError, before any work.
class BenchTempFolder {
public:
  explicit BenchTempFolder(const std::string& name);
  ~BenchTempFolder();
  BenchTempFolder(const BenchTempFolder&) = delete;
  BenchTempFolder& operator=(const BenchTempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

int tune_command(int argc, char** argv, int first);

// bench's subcommands that live in files of their own.
int bench_memory(int argc, char** argv, int first);
int bench_quality(int argc, char** argv, int first);
int bench_baselines(int argc, char** argv, int first);

class Args;
// A flag whose value is a JSON text (--paper-options, --ml-options): parsed, or a usage error.
nlohmann::json json_flag(const Args& args, const char* flag);
// --figure FILE: a .png, .pdf or .svg file in a folder that can be written (made if needed); "" when absent.
std::string figure_flag(const Args& args);
// "machine: CPU (family F, model M), N CPUs, Kriging kernels COPY", printed under every benchmark.
// "machine: CPU (family F, model M), N CPUs, Kriging kernels COPY, load average L1 L5 L15", printed
// under every benchmark, and the same as JSON ({"line", "cpus", "kernels", "load_average"}) in
// every benchmark's and sweep run's record.
std::string machine_line();
nlohmann::json machine_json();

}  // namespace egompc::app
