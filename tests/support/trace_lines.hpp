// A version-3 trace file (JSON Lines, engine/mpc/trace.hpp) read into one JSON document shaped
// like version 2: the header's keys, "steps" (each step as written, with its "flown" states),
// and the closing line's "summary" and "final_state". For the CLI and window tests, which use
// the egompc command and do not link the engine.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

inline nlohmann::json read_trace_lines(const std::string& filename) {
  std::ifstream in(filename);
  if (!in) throw std::runtime_error("cannot open " + filename);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(filename + " is empty");
  nlohmann::json doc = nlohmann::json::parse(line);
  doc["steps"] = nlohmann::json::array();
  bool ended = false;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line);
    if (j.contains("step")) {
      doc["steps"].push_back(j["step"]);
    } else if (j.contains("end")) {
      doc["summary"] = j["end"]["summary"];
      doc["final_state"] = j["end"]["final_state"];
      ended = true;
    }
  }
  if (!ended) throw std::runtime_error(filename + " has no closing line");
  return doc;
}
