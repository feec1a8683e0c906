// How the run's HDF5 output survives a crash (docs/output.md): a snapshot is in the run file
// only once flush() published it (a snapshot left open is discarded, its file removed); a
// continued run's file (Hdf5Resume) holds exactly what the checkpoint had seen, so it ends
// like the uninterrupted run's (same links, series, .xmf text); a continuation refuses an
// earlier file that holds less than its checkpoint counts; and a full disk while a snapshot
// is written throws OutputError and leaves the published files as they were.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "src/output/hdf5_output.hpp"
#include "src/output/run_output.hpp"
#include "src/util/output_error.hpp"
#include "tests/io_test_support.hpp"

namespace pollen::output {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;
using test::error_of;
using test::read_text;

fs::path fresh_dir(const std::string& name) {
  return test::fresh_dir("pollen_output_resume_test", name);
}

// The links (names) under `group` of the file and /series/t, read with the HDF5 C API.
struct Contents {
  std::vector<std::string> gas, planes;
  std::vector<double> t;
};
std::vector<std::string> names_in(hid_t f, const char* group) {
  std::vector<std::string> names;
  if (H5Lexists(f, group, H5P_DEFAULT) <= 0) return names;
  H5G_info_t info;
  H5Gget_info_by_name(f, group, &info, H5P_DEFAULT);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[64];
    H5Lget_name_by_idx(f, group, H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    names.emplace_back(name);
  }
  return names;
}
Contents contents(const fs::path& file) {
  Contents c;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return c;
  c.gas = names_in(f, "/gas");
  c.planes = names_in(f, "/planes");
  const hid_t set = H5Dopen2(f, "/series/t", H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  c.t.resize(H5Sget_simple_extent_npoints(space));
  if (!c.t.empty()) H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.t.data());
  // A dataset through its link: the snapshot files are found beside the run file.
  if (!c.gas.empty()) {
    const std::string k = "/gas/" + c.gas.front() + "/k";
    const hid_t linked = H5Dopen2(f, k.c_str(), H5P_DEFAULT);
    EXPECT_GE(linked, 0) << file << ":" << k;
    if (linked >= 0) H5Dclose(linked);
  }
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(f);
  return c;
}

struct Gas {
  gas::Grid g;
  gas::GasFields f;
  gas::Field pressure;
  Gas() : g(grid()), f(g), pressure(gas::make_field(g, 1e5)) {}
  static gas::Grid grid() {
    gas::Grid g;
    g.cells = {4, 3, 2};
    g.size = {0.4, 0.6, 1.0};
    return g;
  }
};

// Snapshot i at t = i / 10 (gas and a plane map) and a series row after it.
void write_step(Hdf5Output& out, int i, const Gas& gas) {
  const double t = 0.1 * i;
  out.write_gas(i, t, gas.g, gas.f, gas.pressure);
  out.write_array(fmt::format("/planes/{:05d}/xz", i), "count", {2, 2}, {1.0, 2.0, 3.0, 4.0 + i},
                  "1", t);
  out.append_series({.t = t, .n_out = {std::uint64_t(i)}});
  out.flush();
}

TEST(Hdf5Output, UnpublishedSnapshotIsDiscarded) {
  const fs::path dir = fresh_dir("discarded");
  const Gas gas;
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {"top"});
    write_step(out, 0, gas);
    out.write_gas(1, 0.1, gas.g, gas.f, gas.pressure);  // no flush: a crash at this point
  }
  EXPECT_TRUE(fs::exists(dir / "run_00000.h5"));
  EXPECT_FALSE(fs::exists(dir / "run_00001.h5"));
  EXPECT_FALSE(fs::exists(dir / "run_00001.h5.tmp"));
  EXPECT_EQ(contents(dir / "run.h5").gas, (std::vector<std::string>{"00000", "grid"}));
}

TEST(Hdf5Output, ResumedFileEndsAsTheUninterruptedOne) {
  const Gas gas;
  const fs::path whole = fresh_dir("whole"), cut = fresh_dir("cut"), moved = fresh_dir("moved");
  {
    Hdf5Output out(whole / "run.h5", "[case]\n", {"top"});
    for (int i = 0; i < 4; ++i) write_step(out, i, gas);
  }
  // A run that got to snapshot 3 and a fourth row, with a checkpoint after two of each.
  {
    Hdf5Output out(cut / "run.h5", "[case]\n", {"top"});
    for (int i = 0; i < 3; ++i) write_step(out, i, gas);
    out.append_series({.t = 0.35, .n_out = {9}});
    out.flush();
  }
  const Hdf5Resume seen{cut / "run.h5", 2, 2};
  {
    Hdf5Output out(cut / "run.h5", "[case]\n", {"top"}, seen);
    const Contents at = contents(cut / "run.h5");
    EXPECT_EQ(at.gas, (std::vector<std::string>{"00000", "00001", "grid"}));
    EXPECT_EQ(at.t, (std::vector<double>{0.0, 0.1}));
    EXPECT_FALSE(fs::exists(cut / "run_00002.h5"));  // written again by the continued run
    EXPECT_EQ(out.series_rows(), 2u);
    for (int i = 2; i < 4; ++i) write_step(out, i, gas);
  }
  // Continued into another folder: the kept snapshot files are copied there.
  {
    Hdf5Output out(moved / "run.h5", "[case]\n", {"top"}, Hdf5Resume{cut / "run.h5", 2, 2});
    for (int i = 2; i < 4; ++i) write_step(out, i, gas);
  }
  for (const fs::path& dir : {cut, moved}) {
    const Contents a = contents(whole / "run.h5"), b = contents(dir / "run.h5");
    EXPECT_EQ(a.gas, b.gas) << dir;
    EXPECT_EQ(a.planes, b.planes) << dir;
    EXPECT_EQ(a.t, b.t) << dir;
    EXPECT_EQ(read_text(whole / "run.xmf"), read_text(dir / "run.xmf")) << dir;
    for (int i = 0; i < 4; ++i) {
      const std::string name = fmt::format("run_{:05d}.h5", i);
      EXPECT_EQ(fs::file_size(whole / name), fs::file_size(dir / name)) << dir / name;
    }
  }
  EXPECT_EQ(contents(whole / "run.h5").planes,
            (std::vector<std::string>{"00000", "00001", "00002", "00003"}));
}

TEST(Hdf5Output, ResumeRefusesAFileThatHoldsLess) {
  const fs::path dir = fresh_dir("less");
  const Gas gas;
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {"top"});
    write_step(out, 0, gas);
  }
  EXPECT_THAT(
      error_of([&] {
        Hdf5Output out(dir / "again.h5", "[case]\n", {"top"}, Hdf5Resume{dir / "run.h5", 1, 5});
      }),
      AllOf(HasSubstr("/series/t"), HasSubstr("holds 1 rows"), HasSubstr("counts 5")));
  EXPECT_THAT(
      error_of([&] {
        Hdf5Output out(dir / "again.h5", "[case]\n", {"top"}, Hdf5Resume{dir / "run.h5", 2, 1});
      }),
      AllOf(HasSubstr("run_00001.h5"), HasSubstr("counts 2 snapshots")));
}

TEST(Hdf5Output, FullDiskLeavesThePublishedFiles) {
  const fs::path dir = fresh_dir("full");
  const Gas gas;
  Hdf5Output out(dir / "run.h5", "[case]\n", {"top"});
  write_step(out, 0, gas);
  const std::string before = read_text(dir / "run.h5"), xmf = read_text(dir / "run.xmf");
  fs::create_symlink("/dev/full", dir / "run_00001.h5.tmp");
  EXPECT_THAT(error_of([&] { write_step(out, 1, gas); }),
              AllOf(HasSubstr("run_00001.h5.tmp"), HasSubstr("No space left on device")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "run_00001.h5.tmp")));
  EXPECT_EQ(read_text(dir / "run.h5"), before);
  EXPECT_EQ(read_text(dir / "run.xmf"), xmf);
  EXPECT_EQ(contents(dir / "run.h5").gas, (std::vector<std::string>{"00000", "grid"}));
  // And the run file's own temporary name on a full disk.
  fs::create_symlink("/dev/full", dir / "run.h5.tmp");
  out.append_series({.t = 0.5, .n_out = {1}});
  try {
    out.flush();
    ADD_FAILURE() << "flush onto a full disk did not throw";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("run.h5.tmp"), HasSubstr("No space left on device")));
  }
  EXPECT_EQ(read_text(dir / "run.h5"), before);
}

// An output time within half a step after the step a checkpoint was written after is written
// at that step; the continued run, which starts at the checkpoint's time (before the output
// time), must not write it again: the schedule's position is kept, not inferred from t.
TEST(RunOutput, ContinuedScheduleDoesNotRepeatATimeAlreadyWritten) {
  const fs::path dir = fresh_dir("schedule");
  OutputSpec spec;
  spec.times = {0.0104, 0.03};
  spec.piv_times = {};
  const double dt = 0.01;
  OutputProgress seen;
  {
    RunOutput out(dir / "run.h5", "[case]\n", {"top"}, spec, 1.0, 0.05);
    EXPECT_FALSE(out.after_step(0.0, dt).snapshot);
    EXPECT_TRUE(out.after_step(0.01, dt).snapshot);  // 0.0104 <= 0.01 + dt / 2
    seen = out.progress();
  }
  EXPECT_EQ(seen.times_passed, 1u);
  RunOutput resumed(dir / "run.h5", "[case]\n", {"top"}, spec, 1.0, 0.05, dir / "run.h5", seen);
  EXPECT_FALSE(resumed.after_step(0.02, dt).snapshot);
  EXPECT_TRUE(resumed.after_step(0.03, dt).snapshot);
}

// Output time 0 is the initial state: due when the run asks before its first step (t = 0),
// once; later times as usual.
TEST(RunOutput, TimeZeroIsTheInitialState) {
  const fs::path dir = fresh_dir("time_zero");
  OutputSpec spec;
  spec.times = {0.0, 0.03};
  spec.piv_times = {};
  const double dt = 0.01;
  RunOutput out(dir / "run.h5", "[case]\n", {"top"}, spec, 1.0, 0.05);
  EXPECT_TRUE(out.after_step(0.0, dt).snapshot);
  EXPECT_FALSE(out.after_step(0.0, dt).snapshot);
  EXPECT_FALSE(out.after_step(0.01, dt).snapshot);
  EXPECT_FALSE(out.after_step(0.02, dt).snapshot);
  EXPECT_TRUE(out.after_step(0.03, dt).snapshot);
  EXPECT_EQ(out.progress().times_passed, 2u);
}

}  // namespace
}  // namespace pollen::output
