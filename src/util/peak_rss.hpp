#pragma once
#include <cstddef>

namespace pollen {
/// Peak resident set size of this process so far [bytes] (getrusage ru_maxrss).
std::size_t peak_rss_bytes();
}  // namespace pollen
