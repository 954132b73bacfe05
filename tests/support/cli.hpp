// The egompc command run as a user runs it, for the tests of tests/app/: its exit code and what
// it printed, and the folders and names the tests look at.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cli_support {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;      // stdout, then stderr (for messages)
  std::string stdout_;  // stdout alone (for what a program parses: a progress line on stderr never mixes in)
};

// env: assignments for this run alone, before the command ("PATH=/nowhere TMPDIR=/x"), or "".
inline Result egompc(const std::string& args, const std::string& env = "") {
  const std::string err_file = (fs::temp_directory_path() / ("egompc_cli_stderr_" + std::to_string(::getpid()))).string();
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + EGOMPC_BINARY + " " + args + " 2>" + err_file;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  std::ifstream e(err_file, std::ios::binary);
  std::ostringstream err;
  err << e.rdbuf();
  fs::remove(err_file);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out + err.str(), out};
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Per process: CTest runs each test in its own process, several at once.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("egompc_cli_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// This machine's name as egompc's temporary file names carry it (".tmp.NAME.HOST.PID").
inline std::string temp_host() {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  std::string h;
  for (char c : std::string(host)) h += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  return h.empty() ? "host" : h.substr(0, 64);
}

}  // namespace cli_support
