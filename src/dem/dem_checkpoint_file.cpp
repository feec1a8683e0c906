#include "src/dem/dem_checkpoint_file.hpp"

#include <fmt/format.h>

#include <memory>

#include "src/util/atomic_binary_file.hpp"

namespace pollen {

namespace {
constexpr char kMagic[] = "pollen dem checkpoint";
constexpr std::uint32_t kFormat = 1;

std::filesystem::path path_in(const std::filesystem::path& dir) {
  return dir / "checkpoint.bin";
}

// Opens the file and reads its header, checking the case.
std::unique_ptr<std::FILE, FileCloser> open_checked(const std::filesystem::path& dir,
                                                    const std::string& case_text,
                                                    std::unique_ptr<BinaryReader>& reader) {
  const auto path = path_in(dir);
  auto f = open_binary(path, "no checkpoint to restart from");
  reader = std::make_unique<BinaryReader>(f.get(), path.string());
  if (reader->text("magic") != kMagic) reader->fail("not a DEM-only pollen checkpoint");
  if (const auto v = reader->value<std::uint32_t>("format"); v != kFormat)
    reader->fail(fmt::format("format {} (this build reads {})", v, kFormat));
  if (reader->text("case") != case_text)
    reader->fail(
        "it was written for a different case: the resolved case file (every key but "
        "time.t_end, with the --set overrides) must be the same as when it was written");
  return f;
}
}  // namespace

void write_dem_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                          const DemSystem& dem) {
  write_binary_atomically(path_in(dir), [&](BinaryWriter& out) {
    out.text("magic", kMagic);
    out.value("format", kFormat);
    out.text("case", case_text);
    dem.save_state(out);
  });
}

void check_dem_checkpoint_case(const std::filesystem::path& dir, const std::string& case_text) {
  std::unique_ptr<BinaryReader> reader;
  open_checked(dir, case_text, reader);
}

void read_dem_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                         DemSystem& dem) {
  std::unique_ptr<BinaryReader> reader;
  auto f = open_checked(dir, case_text, reader);
  dem.load_state(*reader);
  reader->finish();
}

}  // namespace pollen
