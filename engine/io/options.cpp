#include "engine/io/options.hpp"

namespace egompc::engine {

namespace {

// 10000 -> "10,000"; 1e-8 -> "1e-08"; 0.25 -> "0.25" (integers with thousands separators).
std::string number_text(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15 && std::abs(x) >= 1000) {
    std::string digits = std::to_string(static_cast<long long>(std::abs(x)));
    std::string out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
      out += digits[i];
    }
    return (x < 0 ? "-" : "") + out;
  }
  return format_number(x);
}

}  // namespace

std::string describe_option_range(const OptionRange& r, bool integer) {
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  std::string s;
  if (has_lo && has_hi && !r.lo_open && !r.hi_open) s = number_text(r.lo) + " to " + number_text(r.hi);
  else if (has_lo && has_hi)
    s = (r.lo_open ? "> " : ">= ") + number_text(r.lo) + (r.hi_open ? " and < " : ", at most ") + number_text(r.hi);
  else if (has_lo) s = (r.lo_open ? "> " : ">= ") + number_text(r.lo);
  else if (has_hi) s = "<= " + number_text(r.hi);
  else s = integer ? "any integer" : "any finite number";
  if (r.zero_means) s += std::string(", or 0 (") + r.zero_means + ")";
  return s;
}

}  // namespace egompc::engine
