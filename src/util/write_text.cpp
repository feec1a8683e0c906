#include "src/util/write_text.hpp"

#include <fmt/os.h>

namespace pollen {
void write_text(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    auto out = fmt::output_file(tmp);
    out.print("{}", text);
  }
  std::filesystem::rename(tmp, path);
}
}  // namespace pollen
