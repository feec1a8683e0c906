// Every write is checked (src/util/output_file.hpp): a full disk (/dev/full), a file over the
// size limit (RLIMIT_FSIZE, with SIGXFSZ ignored as `pollen` does) and a folder that cannot
// be made each throw OutputError naming the file and the system's reason, and a file written
// atomically keeps its previous content and leaves no temporary file behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "src/util/atomic_binary_file.hpp"
#include "src/util/output_error.hpp"
#include "src/util/output_file.hpp"
#include "src/util/write_text.hpp"
#include "tests/io_test_support.hpp"

namespace pollen {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;
using test::read_text;

fs::path fresh_dir(const std::string& name) {
  return test::fresh_dir("pollen_output_file_test", name);
}

// The message of the OutputError f throws ("no OutputError" if none).
std::string output_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "no OutputError";
}

TEST(OutputFile, FullDiskNamesTheFileAndTheReason) {
  EXPECT_THAT(output_error_of([] {
                OutputFile f("/dev/full", OutputFile::Mode::truncate);
                f.write("a line\n");
                f.flush();
              }),
              AllOf(HasSubstr("/dev/full"), HasSubstr("No space left on device")));
  // Large blocks bypass the buffer and fail at once.
  EXPECT_THAT(output_error_of([] {
                OutputFile f("/dev/full", OutputFile::Mode::append);
                const std::string block(1 << 20, 'x');
                f.write(block);
              }),
              HasSubstr("No space left on device"));
}

TEST(OutputFile, AtomicWriteToAFullDiskKeepsThePreviousFile) {
  const fs::path dir = fresh_dir("atomic");
  const fs::path file = dir / "summary.json";
  write_text(file, "before\n");
  // The temporary name leads to a full disk: the write fails, the file keeps its content, and
  // the temporary name is gone.
  fs::create_symlink("/dev/full", temporary_path(file));
  EXPECT_THAT(
      output_error_of([&] { write_text(file, "after\n"); }),
      AllOf(HasSubstr(temporary_path(file).string()), HasSubstr("No space left on device")));
  EXPECT_EQ(read_text(file), "before\n");
  EXPECT_FALSE(fs::exists(fs::symlink_status(temporary_path(file))));
  write_text(file, "after\n");
  EXPECT_EQ(read_text(file), "after\n");
}

TEST(OutputFile, SizeLimitGivesFileTooLarge) {
  const fs::path dir = fresh_dir("limit");
  const fs::path file = dir / "checkpoint.bin";
  write_binary_atomically(file, [](BinaryWriter& out) { out.text("small", "fits"); });
  const std::string before = read_text(file);
  // 64 KiB: the next checkpoint (1 MiB) stops part-way, as under `ulimit -f 64`.
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit;
  getrlimit(RLIMIT_FSIZE, &old_limit);
  rlimit limit = old_limit;
  limit.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  const std::string message = output_error_of([&] {
    write_binary_atomically(file, [](BinaryWriter& out) {
      const std::vector<double> big(1 << 17, 1.0);
      out.vector("big", big);
    });
  });
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_THAT(message, AllOf(HasSubstr("checkpoint.bin.tmp"), HasSubstr("File too large")));
  EXPECT_EQ(read_text(file), before);
  EXPECT_FALSE(fs::exists(temporary_path(file)));
}

TEST(OutputFile, FolderThatCannotBeMadeIsNamed) {
  EXPECT_THAT(output_error_of([] { make_directories("/dev/full/run"); }),
              AllOf(HasSubstr("/dev/full/run"), HasSubstr("Not a directory")));
  EXPECT_THAT(
      output_error_of([] { OutputFile f("/dev/full/run/log.txt", OutputFile::Mode::append); }),
      AllOf(HasSubstr("/dev/full/run/log.txt"), HasSubstr("Not a directory")));
}

}  // namespace
}  // namespace pollen
