#include "app/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/io/json_io.hpp"

namespace egompc::app {

Args::Args(std::string usage, std::string summary, std::vector<FlagSpec> flags, int min_positional, int max_positional)
    : usage_(std::move(usage)), summary_(std::move(summary)), flags_(std::move(flags)),
      min_positional_(min_positional), max_positional_(max_positional) {}

const FlagSpec* Args::find(const std::string& name) const {
  for (const auto& f : flags_)
    if (f.name == name) return &f;
  return nullptr;
}

bool Args::parse(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(help().c_str(), stdout);
      return false;
    }
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string value;
      bool inline_value = false;
      if (const auto eq = a.find('='); eq != std::string::npos) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
        inline_value = true;
      }
      const FlagSpec* f = find(a);
      if (!f) {
        std::vector<std::string> names;
        for (const auto& g : flags_) names.push_back(g.name);
        const std::string near = engine::nearest_key(a, names);
        throw UsageError(a, "unknown flag" + (near.empty() ? std::string() : " (did you mean " + near + "?)") +
                                "; see --help");
      }
      if (f->value_name.empty()) {
        if (inline_value) throw UsageError(a, "takes no value, got \"" + value + "\"");
      } else if (!inline_value) {
        if (i + 1 >= argc) throw UsageError(a, "expects a value " + f->value_name);
        value = argv[++i];
      }
      given_.emplace_back(a, value);
    } else {
      positional_.push_back(a);
    }
  }
  const int np = static_cast<int>(positional_.size());
  if (np < min_positional_) throw UsageError(usage_, "missing argument; see --help");
  if (np > max_positional_) throw UsageError(positional_[static_cast<std::size_t>(max_positional_)], "unexpected argument; see --help");
  return true;
}

bool Args::has(const std::string& flag) const {
  for (const auto& g : given_)
    if (g.first == flag) return true;
  return false;
}

std::string Args::value(const std::string& flag, const std::string& fallback) const {
  std::string v = fallback;
  for (const auto& g : given_)
    if (g.first == flag) v = g.second;  // the last one wins
  return v;
}

long long Args::integer(const std::string& flag, long long fallback, long long min, long long max) const {
  if (!has(flag)) return fallback;
  const std::string s = value(flag);
  long long v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size())
    throw UsageError(flag, "expects an integer, got \"" + s + "\"");
  if (v < min || v > max)
    throw UsageError(flag, "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " + s);
  return v;
}

double Args::number(const std::string& flag, double fallback, double min, double max) const {
  return has(flag) ? parse_number(flag, value(flag), min, max) : fallback;
}

double parse_number(const std::string& flag, const std::string& s, double min, double max) {
  double v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(flag, "expects a number, got \"" + s + "\"");
  if (v < min || v > max)
    throw UsageError(flag, "must be between " + engine::format_number(min) + " and " + engine::format_number(max) +
                               ", got " + s);
  return v;
}

std::string Args::help() const {
  std::ostringstream h;
  h << "usage: " << usage_ << "\n\n" << summary_ << "\n";
  if (!flags_.empty()) {
    h << "\nflags:\n";
    for (const auto& f : flags_) {
      std::string left = "  " + f.name + (f.value_name.empty() ? "" : " " + f.value_name);
      if (left.size() < 26) left.resize(26, ' ');
      else left += "\n" + std::string(26, ' ');
      h << left << f.help << "\n";
    }
  }
  h << "  --help                  show this help\n";
  return h.str();
}

std::vector<double> parse_number_list(const std::string& flag, const std::string& text, double min, double max) {
  std::vector<double> out;
  for (const auto& item : split_list(text)) out.push_back(parse_number(flag, item, min, max));
  if (out.empty()) throw UsageError(flag, "expects at least one number");
  return out;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ','))
    if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace egompc::app
