#include "app/table.hpp"

#include <algorithm>
#include <cmath>

namespace egompc::app {

std::string fixed(double x, int digits) {
  if (std::isnan(x)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

void Table::print(std::FILE* out) const {
  std::vector<std::size_t> w(header_.size());
  for (std::size_t c = 0; c < header_.size(); ++c) w[c] = header_[c].size();
  for (const auto& r : rows_)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
  auto line = [&](const std::vector<std::string>& r, bool head) {
    for (std::size_t c = 0; c < w.size(); ++c) {
      const std::string cell = c < r.size() ? r[c] : "";
      const bool numeric = !head && !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-');
      const std::string pad(w[c] - cell.size(), ' ');
      std::fputs(c ? "  " : "", out);
      std::fputs((numeric ? pad + cell : cell + pad).c_str(), out);
    }
    std::fputc('\n', out);
  };
  line(header_, true);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  std::fputs((std::string(total > 2 ? total - 2 : 0, '-') + "\n").c_str(), out);
  for (const auto& r : rows_) line(r, false);
}

}  // namespace egompc::app
