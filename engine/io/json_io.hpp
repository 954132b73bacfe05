// Strict reading of JSON objects into our option structs and scenes. nlohmann's defaults
// silently ignore a misspelt key; ObjectReader records every key it reads and, on finish(),
// rejects the rest, suggesting the nearest valid key. Every error names the JSON path, what
// was expected and what was found: `horizon.delta: must be > 0, got -0.5`.
#pragma once

#include <Eigen/Dense>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/error.hpp"
#include "engine/io/files.hpp"

namespace egompc::engine {

using Json = nlohmann::json;

// "a number 3.5", "a string \"abc\"", "an array of 2", ...: what was found, for messages.
std::string describe_json(const Json& j);
// The key among `candidates` closest to `key` by edit distance, or "" if none is close.
std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates);
// Shortest decimal text that reads back to the same double (for messages).
std::string format_number(double x);
// Parse text as JSON; a syntax error becomes InputError(source, "... at line L, column C").
Json parse_json_text(const std::string& text, const std::string& source);
// Read a whole file and parse it (InputError if unreadable, empty or malformed).
Json read_json_file(const std::string& filename);
// Opens `filename` into `in` for binary reading; InputError naming it unless it is a regular file
// of at most `max_bytes` (require_input_file: "is a folder, expected " + what, "is a FIFO, ...")
// or when it cannot be opened. The check every file reader starts with.
void open_for_reading(std::ifstream& in, const std::string& filename, const std::string& what,
                      std::uint64_t max_bytes = kMaxInputFileBytes);
// The same error with the file name in front of its path: "scene.json: horizon.delta: ...".
InputError in_file(const std::string& filename, const InputError& e);
class ObjectReader {
public:
  // path: where this object sits, e.g. "ego.kriging" ("" for the root).
  ObjectReader(const Json& j, std::string path);

  const std::string& path() const { return path_; }
  std::string path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return j_.contains(key); }
  // The raw child, marking the key as known; nullptr when absent.
  const Json* child(const std::string& key);

  // Each reads `key` into `out` if present (keeping the in-class default otherwise), with a
  // type check; `required` variants throw when the key is absent.
  void read(const std::string& key, double& out);
  void read(const std::string& key, int& out);
  void read(const std::string& key, std::uint64_t& out);
  void read(const std::string& key, bool& out);
  void read(const std::string& key, std::string& out);
  void read(const std::string& key, Eigen::VectorXd& out);
  // A string that must be one of `allowed`.
  void read_choice(const std::string& key, std::string& out, const std::vector<std::string>& allowed);
  template <class T>
  void required(const std::string& key, T& out) {
    if (!has(key)) missing(key);
    read(key, out);
  }
  // Throws "KEY: is required but missing", naming a key of the object that looks like a typo
  // of it ("horizn"): the unknown key would otherwise be reported only after this error.
  [[noreturn]] void missing(const std::string& key) const;
  // " (is \"horizn\" a misspelling of it?)" for the first key not yet read that is near `key`, or "".
  std::string misspelling_hint(const std::string& key) const;

  // Keys that are legal but read elsewhere (so finish() does not reject them).
  void accept(const std::string& key) { known_.insert(key); }
  // Throws on the first key never read or accepted, naming the nearest known one.
  void finish() const;

private:
  const Json& j_;
  std::string path_;
  std::set<std::string> known_;
};

// Convert, with the path in any error.
double json_number(const Json& j, const std::string& path);
Eigen::VectorXd json_vector(const Json& j, const std::string& path);
Json vector_to_json(const Eigen::VectorXd& v);
Json matrix_to_json(const Eigen::MatrixXd& m);                  // array of rows
Eigen::MatrixXd json_matrix(const Json& j, const std::string& path);  // array of rows

// Checks shared by every validate().
void require_positive(double x, const std::string& path);
void require_finite(double x, const std::string& path);
void require_at_least(int x, int min, const std::string& path);
// Size-like values have an upper bound too (README, "Bounds"): a typo of 1e9 fails at once.
void require_in_range(int x, int min, int max, const std::string& path);
void require_at_most(double x, double max, const std::string& path);
void require_nonnegative(double x, const std::string& path);

}  // namespace egompc::engine
