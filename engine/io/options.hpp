// One field list per options struct (after MuJoCo's MJOPTION_FIELDS): each option's JSON key,
// the member it sets, its range and its help text, in one place. The list drives reading JSON
// (strict, with the nearest key suggested for a typo), writing JSON, the range checks, the
// README's option tables (`egompc options`, tested to be current) and the window's rows, so a
// new option is one line here and one member in the struct, whose in-class default stays the
// one default. Hand-written validate() keeps only the rules that tie two fields together.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "engine/io/json_io.hpp"

namespace egompc::engine {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The values a numeric option may take: [lo, hi], open at lo or hi when lo_open or hi_open. `zero_means`
// (when set) allows 0 outside that range too, and says what 0 stands for ("10 d").
struct OptionRange {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  const char* zero_means = nullptr;
};

// An option whose C++ type is an enum: read and written as one of `names`.
template <class T>
struct EnumOption {
  std::vector<std::string> names;
  std::string (*get)(const T&);
  void (*set)(T&, const std::string&);
};

template <class T>
struct OptionField {
  using Member = std::variant<int T::*, double T::*, bool T::*, std::string T::*, EnumOption<T>>;
  OptionField(std::string k, Member m, OptionRange r, std::string h, std::vector<std::string> c = {})
      : key(std::move(k)), member(std::move(m)), range(r), help(std::move(h)), choices(std::move(c)) {}
  std::string key;
  Member member;
  OptionRange range;                 // numbers only
  std::string help;
  std::vector<std::string> choices;  // a std::string member: the values it may take
};

template <class T>
using OptionFields = std::vector<OptionField<T>>;

// "int", "number", "bool" or "choice" (a string or enum of named values): for help texts.
template <class T>
const char* option_kind(const OptionField<T>& f) {
  switch (f.member.index()) {
    case 0: return "int";
    case 1: return "number";
    case 2: return "bool";
    default: return "choice";
  }
}

// The choices of a string or enum option ({} for numbers and flags).
template <class T>
std::vector<std::string> option_choices(const OptionField<T>& f) {
  if (const auto* e = std::get_if<EnumOption<T>>(&f.member)) return e->names;
  return f.choices;
}

// Every field present in r's object is read into `o` (the others keep their values); keys
// are marked known, so r.finish() rejects the rest with the nearest field's name.
template <class T>
void read_option_fields(ObjectReader& r, T& o, const OptionFields<T>& fields) {
  for (const auto& f : fields) {
    if (auto p = std::get_if<int T::*>(&f.member)) r.read(f.key, o.*(*p));
    else if (auto q = std::get_if<double T::*>(&f.member)) r.read(f.key, o.*(*q));
    else if (auto b = std::get_if<bool T::*>(&f.member)) r.read(f.key, o.*(*b));
    else if (auto s = std::get_if<std::string T::*>(&f.member)) {
      if (f.choices.empty()) r.read(f.key, o.*(*s));
      else r.read_choice(f.key, o.*(*s), f.choices);
    } else {
      const auto& e = std::get<EnumOption<T>>(f.member);
      std::string v = e.get(o);
      r.read_choice(f.key, v, e.names);
      e.set(o, v);
    }
  }
}

// The fields as one JSON object (nested structs are added by their owner's to_json).
template <class T>
Json option_fields_to_json(const T& o, const OptionFields<T>& fields) {
  Json j = Json::object();
  for (const auto& f : fields) {
    if (auto p = std::get_if<int T::*>(&f.member)) j[f.key] = o.*(*p);
    else if (auto q = std::get_if<double T::*>(&f.member)) j[f.key] = o.*(*q);
    else if (auto b = std::get_if<bool T::*>(&f.member)) j[f.key] = o.*(*b);
    else if (auto s = std::get_if<std::string T::*>(&f.member)) j[f.key] = o.*(*s);
    else j[f.key] = std::get<EnumOption<T>>(f.member).get(o);
  }
  return j;
}

// Checks one number against its range; the message names `path`, the range and the value.
inline void check_option_range(double x, bool integer, const OptionRange& r, const std::string& path) {
  if (r.zero_means && x == 0.0) return;
  if (integer) {  // "must be in [lo, hi], got x", as every integer option's message was
    require_in_range(static_cast<int>(x), static_cast<int>(r.lo), static_cast<int>(r.hi), path);
    return;
  }
  // "must be >= 1e-06, or 0 (the whole box), got -0.1": the message names the meaning of 0 where 0 is allowed.
  const std::string got = (r.zero_means ? std::string(", or 0 (") + r.zero_means + ")" : std::string()) + ", got " + format_number(x);
  if (r.lo_open && !(x > r.lo)) throw InputError(path, "must be > " + format_number(r.lo) + got);
  if (!r.lo_open && !(x >= r.lo)) throw InputError(path, "must be >= " + format_number(r.lo) + got);
  if (r.hi_open && !(x < r.hi)) throw InputError(path, "must be < " + format_number(r.hi) + ", got " + format_number(x));
  if (!(x <= r.hi)) throw InputError(path, "must be <= " + format_number(r.hi) + ", got " + format_number(x));
  require_finite(x, path);
}

// Every numeric field within its range, and every string field one of its choices.
template <class T>
void validate_option_fields(const T& o, const OptionFields<T>& fields, const std::string& path) {
  for (const auto& f : fields) {
    const std::string at = path.empty() ? f.key : path + "." + f.key;
    if (auto p = std::get_if<int T::*>(&f.member)) check_option_range(o.*(*p), true, f.range, at);
    else if (auto q = std::get_if<double T::*>(&f.member)) check_option_range(o.*(*q), false, f.range, at);
    else if (auto s = std::get_if<std::string T::*>(&f.member); s && !f.choices.empty()) {
      bool ok = false;
      std::string list;
      for (const auto& c : f.choices) ok |= c == o.*(*s), list += (list.empty() ? "\"" : ", \"") + c + "\"";
      if (!ok) throw InputError(at, "expected one of " + list + ", got \"" + o.*(*s) + "\"");
    }
  }
}

// The value of field f of `o` as text ("10", "1e-06", "true", "\"slsqp\""), for tables.
template <class T>
std::string option_value_text(const T& o, const OptionField<T>& f) {
  const Json j = option_fields_to_json(o, OptionFields<T>{f});
  const Json& v = j.at(f.key);
  if (v.is_number_float()) return format_number(v.get<double>());
  return v.dump();
}

// "2 to 10,000, or 0 (10 d)", "> 0", "0 to 0.1", "\"slsqp\", \"lbfgs\"", "true, false".
std::string describe_option_range(const OptionRange& r, bool integer);

template <class T>
std::string option_range_text(const OptionField<T>& f) {
  switch (f.member.index()) {
    case 0: return describe_option_range(f.range, true);
    case 1: return describe_option_range(f.range, false);
    case 2: return "true, false";
    default: {
      std::string s;
      for (const auto& c : option_choices(f)) s += (s.empty() ? "`\"" : ", `\"") + c + "\"`";
      return s.empty() ? "any string" : s;
    }
  }
}

}  // namespace egompc::engine
