#include "engine/io/json_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <cctype>

namespace egompc::engine {

std::string format_number(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string describe_json(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return std::string("a boolean ") + (j.get<bool>() ? "true" : "false");
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number " + format_number(j.get<double>());
    case Json::value_t::string: {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "a string \"" + s + "\"";
    }
    case Json::value_t::array: return "an array of " + std::to_string(j.size());
    case Json::value_t::object: return "an object";
    default: return "an unsupported value";
  }
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Close enough to be a typo: at most a third of the longer name, and at least one edit allowed.
  const std::size_t limit = std::max<std::size_t>(2, std::max(key.size(), best.size()) / 3);
  return best_d <= limit ? best : std::string();
}

Json parse_json_text(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(source, "is empty, expected a JSON object");
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann gives a byte offset; turn it into line and column (1-based).
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    // Keep nlohmann's explanation after its "syntax error while parsing ..." preamble.
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    std::ostringstream m;
    m << "invalid JSON at line " << line << ", column " << col << ": " << what;
    throw InputError(source, m.str());
  } catch (const Json::out_of_range& e) {
    // A number literal beyond double range (1e400): nlohmann says which, without a position.
    std::string what = e.what();
    const auto pos = what.find("number overflow");
    throw InputError(source, "invalid JSON: " + (pos != std::string::npos ? what.substr(pos) : what) +
                                 " (numbers must fit in a double, |x| < 1.8e308)");
  }
}

void open_for_reading(std::ifstream& in, const std::string& filename, const std::string& what,
                      std::uint64_t max_bytes) {
  require_input_file(filename, what, max_bytes);
  in.open(filename, std::ios::binary);
  if (!in) throw InputError(filename, "cannot be opened for reading (does it exist?)");
}

Json read_json_file(const std::string& filename) {
  std::ifstream in;
  open_for_reading(in, filename, "a JSON file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_json_text(ss.str(), filename);
}

InputError in_file(const std::string& filename, const InputError& e) {
  if (e.path().empty()) return InputError(filename, e.message());
  return InputError(filename + ": " + e.path(), e.message());
}

ObjectReader::ObjectReader(const Json& j, std::string path) : j_(j), path_(std::move(path)) {
  if (!j_.is_object()) throw InputError(path_.empty() ? "(root)" : path_, "expected an object, got " + describe_json(j_));
}

const Json* ObjectReader::child(const std::string& key) {
  known_.insert(key);
  auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

double json_number(const Json& j, const std::string& path) {
  if (!j.is_number()) throw InputError(path, "expected a number, got " + describe_json(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw InputError(path, "expected a finite number, got " + format_number(x));
  return x;
}

void ObjectReader::read(const std::string& key, double& out) {
  if (const Json* c = child(key)) out = json_number(*c, path_of(key));
}

void ObjectReader::read(const std::string& key, int& out) {
  const Json* c = child(key);
  if (!c) return;
  const std::string p = path_of(key);
  if (!c->is_number()) throw InputError(p, "expected an integer, got " + describe_json(*c));
  const double x = c->get<double>();
  if (!c->is_number_integer() && !c->is_number_unsigned() && x != std::floor(x))
    throw InputError(p, "expected an integer, got " + format_number(x));
  if (x < -2147483648.0 || x > 2147483647.0) throw InputError(p, "integer out of range, got " + format_number(x));
  out = static_cast<int>(x);
}

void ObjectReader::read(const std::string& key, std::uint64_t& out) {
  const Json* c = child(key);
  if (!c) return;
  // A whole number >= 0, held signed or unsigned (a document built in code may hold either).
  if (!c->is_number_unsigned() && !(c->is_number_integer() && c->get<std::int64_t>() >= 0))
    throw InputError(path_of(key), "expected a non-negative integer, got " + describe_json(*c));
  out = c->get<std::uint64_t>();
}

void ObjectReader::read(const std::string& key, bool& out) {
  const Json* c = child(key);
  if (!c) return;
  if (!c->is_boolean()) throw InputError(path_of(key), "expected true or false, got " + describe_json(*c));
  out = c->get<bool>();
}

void ObjectReader::read(const std::string& key, std::string& out) {
  const Json* c = child(key);
  if (!c) return;
  if (!c->is_string()) throw InputError(path_of(key), "expected a string, got " + describe_json(*c));
  out = c->get<std::string>();
}

Eigen::VectorXd json_vector(const Json& j, const std::string& path) {
  if (!j.is_array()) throw InputError(path, "expected an array of numbers, got " + describe_json(j));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = json_number(j[i], path + "[" + std::to_string(i) + "]");
  return v;
}

void ObjectReader::read(const std::string& key, Eigen::VectorXd& out) {
  if (const Json* c = child(key)) out = json_vector(*c, path_of(key));
}

void ObjectReader::read_choice(const std::string& key, std::string& out, const std::vector<std::string>& allowed) {
  const Json* c = child(key);
  if (!c) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  if (!c->is_string()) throw InputError(path_of(key), "expected one of " + list + ", got " + describe_json(*c));
  const std::string s = c->get<std::string>();
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
    throw InputError(path_of(key), "expected one of " + list + ", got \"" + s + "\"");
  out = s;
}

std::string ObjectReader::misspelling_hint(const std::string& key) const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!known_.count(it.key()) && it.key() != key && !nearest_key(it.key(), {key}).empty())
      return " (is \"" + it.key() + "\" a misspelling of it?)";
  return "";
}

void ObjectReader::missing(const std::string& key) const {
  throw InputError(path_of(key), "is required but missing" + misspelling_hint(key));
}

void ObjectReader::finish() const {
  const std::vector<std::string> known(known_.begin(), known_.end());
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (known_.count(it.key())) continue;
    std::string msg = "unknown key";
    const std::string near = nearest_key(it.key(), known);
    if (!near.empty()) msg += " (did you mean \"" + near + "\"?)";
    throw InputError(path_of(it.key()), msg);
  }
}

Json vector_to_json(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Json matrix_to_json(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vector_to_json(m.row(r).transpose()));
  return a;
}

Eigen::MatrixXd json_matrix(const Json& j, const std::string& path) {
  if (!j.is_array()) throw InputError(path, "expected an array of rows, got " + describe_json(j));
  if (j.empty()) return Eigen::MatrixXd(0, 0);
  const Eigen::VectorXd first = json_vector(j[0], path + "[0]");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), first.size());
  for (std::size_t r = 0; r < j.size(); ++r) {
    const std::string p = path + "[" + std::to_string(r) + "]";
    const Eigen::VectorXd row = json_vector(j[r], p);
    if (row.size() != first.size())
      throw InputError(p, "expected " + std::to_string(first.size()) + " numbers, got " + std::to_string(row.size()));
    m.row(static_cast<Eigen::Index>(r)) = row.transpose();
  }
  return m;
}

void require_positive(double x, const std::string& path) {
  if (!(x > 0.0)) throw InputError(path, "must be > 0, got " + format_number(x));
}
void require_finite(double x, const std::string& path) {
  if (!std::isfinite(x)) throw InputError(path, "must be finite, got " + format_number(x));
}
void require_nonnegative(double x, const std::string& path) {
  if (!(x >= 0.0)) throw InputError(path, "must be >= 0, got " + format_number(x));
}
void require_in_range(int x, int min, int max, const std::string& path) {
  if (x >= min && x <= max) return;
  char m[96];
  std::snprintf(m, sizeof m, "must be in [%d, %d], got %d", min, max, x);
  throw InputError(path, m);
}

void require_at_most(double x, double max, const std::string& path) {
  if (!(x <= max)) throw InputError(path, "must be <= " + format_number(max) + ", got " + format_number(x));
}

void require_at_least(int x, int min, const std::string& path) {
  if (x < min) throw InputError(path, "must be >= " + std::to_string(min) + ", got " + std::to_string(x));
}

}  // namespace egompc::engine
