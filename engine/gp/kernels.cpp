#include "engine/gp/kernels.hpp"

#include <cstdlib>
#include <initializer_list>
#include <cstring>

namespace egompc::engine::kernels {

namespace baseline {
extern const Table table;
}
#ifdef EGOMPC_KERNELS_X86_64
namespace v3 {
extern const Table table;
}
namespace v4 {
extern const Table table;
}
#endif

const Table* by_name(const char* name) {
  if (std::strcmp(name, "baseline") == 0) return &baseline::table;
#ifdef EGOMPC_KERNELS_X86_64
  if (std::strcmp(name, "x86-64-v3") == 0) return __builtin_cpu_supports("x86-64-v3") ? &v3::table : nullptr;
  if (std::strcmp(name, "x86-64-v4") == 0) return __builtin_cpu_supports("x86-64-v4") ? &v4::table : nullptr;
#endif
  return nullptr;
}

namespace {
const Table* choose() {
  if (const char* forced = std::getenv("EGOMPC_KERNELS"))
    if (const Table* t = by_name(forced)) return t;
  for (const char* name : {"x86-64-v4", "x86-64-v3"})
    if (const Table* t = by_name(name)) return t;
  return &baseline::table;
}
}  // namespace

const Table& active() {
  static const Table* const table = choose();
  return *table;
}

}  // namespace egompc::engine::kernels
