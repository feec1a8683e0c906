#include "src/util/peak_rss.hpp"

#include <sys/resource.h>

namespace pollen {
std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}
}  // namespace pollen
