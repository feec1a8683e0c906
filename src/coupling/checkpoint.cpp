#include "src/coupling/checkpoint.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace pollen::coupling {

namespace {
constexpr std::uint32_t kFormat = 1;
constexpr char kMagic[] = "pollen checkpoint";

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) {
  return dir / "checkpoint.bin";
}

void write_checkpoint(const std::filesystem::path& dir, const std::string& case_text,
                      const CoupledSystem& sys, const RunCounters& counters) {
  const auto final_path = checkpoint_path(dir);
  const auto tmp_path = dir / "checkpoint.bin.tmp";
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(tmp_path.c_str(), "wb"));
  if (!f) throw std::runtime_error("cannot write the checkpoint " + tmp_path.string());
  BinaryWriter out(f.get());
  out.text("magic", kMagic);
  out.value("format", kFormat);
  out.text("case", case_text);
  out.value("run.runout_bytes", counters.runout_bytes);
  out.value("run.gas_steps_not_converged", counters.gas_steps_not_converged);
  out.value("run.next_checkpoint", counters.next_checkpoint);
  sys.save_state(out);
  out.finish();
  if (std::fflush(f.get()) != 0 || fsync(fileno(f.get())) != 0)
    throw std::runtime_error("cannot flush the checkpoint " + tmp_path.string());
  f.reset();
  std::filesystem::rename(tmp_path, final_path);  // atomic on POSIX file systems
}

namespace {
// Opens the checkpoint and reads its header, checking the case.
std::unique_ptr<std::FILE, FileCloser> open_checkpoint(const std::filesystem::path& dir,
                                                       const std::string& case_text,
                                                       std::unique_ptr<BinaryReader>& reader) {
  const auto path = checkpoint_path(dir);
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error("no checkpoint to restart from: " + path.string());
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
