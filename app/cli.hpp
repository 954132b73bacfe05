// The command line's small strict parser: each command declares its flags once, which gives
// both the parsing and the `--help` text. An unknown flag, a missing value or a malformed
// number is a UsageError (exit 2), named by the flag.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/io/error.hpp"

namespace egompc::app {

struct UsageError : engine::InputError {
  using engine::InputError::InputError;
};

struct FlagSpec {
  std::string name;        // "--seed"
  std::string value_name;  // "N"; empty for a switch
  std::string help;
};

class Args {
public:
  // usage: "egompc run SCENE.json [flags]"; summary: one paragraph; positional: min and max count.
  Args(std::string usage, std::string summary, std::vector<FlagSpec> flags, int min_positional, int max_positional);

  // Parses argv[first..argc). Returns false if --help was given (the help text is printed).
  bool parse(int argc, char** argv, int first);

  bool has(const std::string& flag) const;
  std::string value(const std::string& flag, const std::string& fallback = "") const;
  long long integer(const std::string& flag, long long fallback, long long min, long long max) const;
  double number(const std::string& flag, double fallback, double min, double max) const;
  const std::vector<std::string>& positional() const { return positional_; }
  std::string help() const;

private:
  const FlagSpec* find(const std::string& name) const;
  std::string usage_, summary_;
  std::vector<FlagSpec> flags_;
  int min_positional_, max_positional_;
  std::vector<std::pair<std::string, std::string>> given_;
  std::vector<std::string> positional_;
};

// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> split_list(const std::string& s);
// A finite number within [min, max] given to `flag` (UsageError naming it otherwise); and a
// comma-separated list of them, at least one.
double parse_number(const std::string& flag, const std::string& text, double min, double max);
std::vector<double> parse_number_list(const std::string& flag, const std::string& text, double min, double max);

}  // namespace egompc::app
