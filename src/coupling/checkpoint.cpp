#include "src/coupling/checkpoint.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "src/util/atomic_binary_file.hpp"

namespace pollen::coupling {

namespace {
constexpr std::uint32_t kFormat = 1;
constexpr char kMagic[] = "pollen checkpoint";

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) {
  return dir / "checkpoint.bin";
}

void write_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                      const CoupledSystem& sys, const RunCounters& counters) {
  write_binary_atomically(checkpoint_path(dir), [&](BinaryWriter& out) {
    out.text("magic", kMagic);
    out.value("format", kFormat);
    out.text("case", case_text);
    out.value("run.runout_bytes", counters.runout_bytes);
    out.value("run.gas_steps_not_converged", counters.gas_steps_not_converged);
    out.value("run.next_checkpoint", counters.next_checkpoint);
    sys.save_state(out);
  });
}

namespace {
// Opens the checkpoint and reads its header, checking the case.
std::unique_ptr<std::FILE, FileCloser> open_checkpoint(const std::filesystem::path& dir,
                                                       const std::string& case_text,
                                                       std::unique_ptr<BinaryReader>& reader) {
  const auto path = checkpoint_path(dir);
  auto f = open_binary(path, "no checkpoint to restart from");
  reader = std::make_unique<BinaryReader>(f.get(), path.string());
  BinaryReader& in = *reader;
  if (in.text("magic") != kMagic) in.fail("not a pollen checkpoint");
  if (const auto v = in.value<std::uint32_t>("format"); v != kFormat)
    in.fail(fmt::format("format {} (this build reads {})", v, kFormat));
  if (in.text("case") != case_text)
    in.fail(
        "it was written for a different case: the resolved case file (every key but "
        "time.t_end, with the --set overrides) must be the same as when it was written "
        "(compare with case_resolved.toml in its folder)");
  return f;
}
}  // namespace

void check_checkpoint_case(const std::filesystem::path& dir, const std::string& case_text) {
  std::unique_ptr<BinaryReader> reader;
  open_checkpoint(dir, case_text, reader);
}

RunCounters read_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                            CoupledSystem& sys) {
  std::unique_ptr<BinaryReader> reader;
  auto f = open_checkpoint(dir, case_text, reader);
  BinaryReader& in = *reader;
  RunCounters c;
  c.runout_bytes = in.value<std::uint64_t>("run.runout_bytes");
  c.gas_steps_not_converged = in.value<std::uint64_t>("run.gas_steps_not_converged");
  c.next_checkpoint = in.value<double>("run.next_checkpoint");
  sys.load_state(in);
  in.finish();
  return c;
}

}  // namespace pollen::coupling
