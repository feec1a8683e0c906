// The parts of `pollen sweep` that need no run (docs/sweeps.md):
// - an axis's values reach the case exactly: every value set() reads back from the text the
//   sweep gives it has the bits of the sweep file's value (0.1, 1/3, 3.7e-6, 4.0 as a float,
//   integers as integers, strings and arrays);
// - ranges: both ends exactly as given, linear steps even, logarithmic ratios even (to 1e-15
//   relative), integer ranges integers;
// - the combinations: a product, the first axis slowest, zipped axes (and chains of them) one
//   factor; each variant's overrides in order, its name from its values and the hash of its
//   resolved case, which the [results] table leaves alone and a value changes;
// - variants that share their established gas have one gas hash, another gas set-up another;
// - CSV fields quoted as RFC 4180 says; runout rows named by their nominal times.
// Expectation: exact, except the logarithmic ratios.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "src/io/case_file.hpp"
#include "src/io/sweep_file.hpp"
#include "src/sweep/results_table.hpp"
#include "src/sweep/variants.hpp"

namespace pollen::sweep {
namespace {

namespace fs = std::filesystem;

// A sweep file (and the small coupled case it names) in a fresh folder.
class SweepFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir =
        fs::temp_directory_path() /
        ("pollen_test_sweep_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(m_dir / name) << text;
    return (m_dir / name).string();
  }
  std::string sweep(const std::string& axes) const {
    return write("s.toml", "[sweep]\ncase = \"" POLLEN_SOURCE_DIR
                           "/cases/demo.toml\"\nset = [\"grid.cells=[25, 10, 10]\"]\n" +
                               axes);
  }

  fs::path m_dir;
};

double number_of(const std::string& toml_text) {
  CaseFile f = CaseFile::parse("", "t");
  f.set("a.b=" + toml_text);
  return f.number("a.b");
}

TEST_F(SweepFiles, ValuesReachTheCaseWithEveryBit) {
  const SweepFile s = read_sweep_file(
      sweep("[axes.x]\nkey = \"contact.k_n\"\nvalues = [0.1, 0.3333333333333333, 3.7e-6, 4.0, "
            "1e300]\n"));
  ASSERT_EQ(s.axes.size(), 1u);
  const auto& v = s.axes[0].values;
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], "0.1");
  EXPECT_EQ(number_of(v[1]), 1.0 / 3.0);
  EXPECT_EQ(number_of(v[2]), 3.7e-6);
  EXPECT_EQ(v[3], "4.0");  // a float stays a float
  EXPECT_EQ(number_of(v[4]), 1e300);
  const SweepFile t = read_sweep_file(
      sweep("[axes.n]\nkey = \"coupling.dem_steps_per_gas_step\"\nvalues = [10, 20]\n"
            "[axes.g]\nkey = \"coupling.initial_gas\"\nvalues = [\"at_rest\", \"a\\\"b\"]\n"
            "[axes.f]\nkey = \"body.frame_acceleration\"\nvalues = [[-2.0, 0, 0.5]]\n"));
  EXPECT_EQ(t.axes[0].values, (std::vector<std::string>{"10", "20"}));
  CaseFile f = CaseFile::parse("", "t");
  f.set("a.r=" + t.axes[1].values[0]);
  f.set("a.s=" + t.axes[1].values[1]);
  EXPECT_EQ(f.string("a.r"), "at_rest");
  EXPECT_EQ(f.string("a.s"), "a\"b");
  EXPECT_EQ(t.axes[2].values[0], "[-2.0, 0, 0.5]");
}

TEST(SweepRanges, EndsExactStepsEven) {
  const auto lin = range_values(0.1, 0.7, 4, false, false);
  ASSERT_EQ(lin.size(), 4u);
  EXPECT_EQ(lin.front(), "0.1");
  EXPECT_EQ(lin.back(), "0.7");
  EXPECT_EQ(number_of(lin[1]), 0.1 + 0.6 * (1.0 / 3.0));
  const auto log = range_values(4.0, 4000.0, 4, true, false);
  EXPECT_EQ(log.front(), "4.0");
  EXPECT_EQ(log.back(), "4000.0");
  EXPECT_NEAR(number_of(log[1]) / 4.0, 10.0, 1e-14);
  EXPECT_NEAR(number_of(log[2]) / number_of(log[1]), 10.0, 1e-14);
  EXPECT_EQ(range_values(2, 10, 5, false, true),
            (std::vector<std::string>{"2", "4", "6", "8", "10"}));
}

TEST_F(SweepFiles, IntegerRangesStayIntegersUnlessTheStepIsNot) {
  const SweepFile s = read_sweep_file(
      sweep("[axes.n]\nkey = \"coupling.dem_steps_per_gas_step\"\nlinear = [10, 40, 4]\n"
            "[axes.m]\nkey = \"contact.k_n\"\nlinear = [1, 2, 3]\n"));
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"10", "20", "30", "40"}));
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"1.0", "1.5", "2.0"}));
}

TEST_F(SweepFiles, ProductWithZippedAxesAsOneFactor) {
  const SweepFile s = read_sweep_file(sweep(
      "[axes.k]\nkey = \"contact.k_n\"\nvalues = [4.0, 8.0, 16.0]\n"
      "[axes.e]\nkey = \"contact.restitution\"\nvalues = [0.5, 0.9]\n"
      "[axes.dt]\nkey = \"time.dt\"\nvalues = [3e-6, 2e-6, 1e-6]\nzip_with = \"k\"\n"
      "[axes.mu]\nkey = \"contact.friction\"\nvalues = [0.1, 0.2, 0.3]\nzip_with = \"dt\"\n"));
  const auto v = make_variants(s);
  ASSERT_EQ(v.size(), 6u);  // 3 (k with dt with mu) x 2 (e)
  EXPECT_EQ(v[0].values, (std::vector<std::string>{"4.0", "0.5", "3e-06", "0.1"}));
  EXPECT_EQ(v[1].values, (std::vector<std::string>{"4.0", "0.9", "3e-06", "0.1"}));
  EXPECT_EQ(v[5].values, (std::vector<std::string>{"16.0", "0.9", "1e-06", "0.3"}));
  EXPECT_EQ(v[5].sets, (std::vector<std::string>{"grid.cells=[25, 10, 10]", "contact.k_n=16.0",
                                                 "contact.restitution=0.9", "time.dt=1e-06",
                                                 "contact.friction=0.3"}));
  EXPECT_EQ(v[5].name, "k=16.0_e=0.9_dt=1e-06_mu=0.3-" + v[5].hash);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(v[i].hash, v[j].hash);
}

// Many axes with long names: each folder name is cut to the 255 bytes a file system takes
// (NAME_MAX), keeps its hash at the end, and the names stay distinct.
TEST_F(SweepFiles, LongFolderNamesAreCutToNameMaxKeepingTheHash) {
  const std::pair<const char*, const char*> keys[] = {{"contact.k_n", "[4.0, 5.0]"},
                                                      {"contact.k_t", "[4.0, 5.0]"},
                                                      {"contact.restitution", "[0.8, 0.9]"},
                                                      {"contact.friction", "[0.2, 0.3]"},
                                                      {"time.dt", "[3.7e-06, 3.0e-06]"},
                                                      {"contact.rolling_friction", "[0.01, 0.02]"},
                                                      {"contact.surface_energy", "[0.0, 0.01]"}};
  std::string axes;
  for (const auto& [key, values] : keys) {
    std::string name = std::string("a_long_axis_name_for_") + key;
    std::replace(name.begin(), name.end(), '.', '_');
    axes += fmt::format("[axes.{}]\nkey = \"{}\"\nvalues = {}\n", name, key, values);
    if (std::string(key) != "contact.k_n")
      axes += "zip_with = \"a_long_axis_name_for_contact_k_n\"\n";
  }
  const auto v = make_variants(read_sweep_file(sweep(axes)));
  ASSERT_EQ(v.size(), 2u);
  for (const auto& variant : v) {
    EXPECT_EQ(variant.name.size(), 255u) << variant.name;
    EXPECT_TRUE(variant.name.ends_with("-" + variant.hash)) << variant.name;
  }
  EXPECT_NE(v[0].name, v[1].name);
}

TEST_F(SweepFiles, HashLeavesResultsOutAndGasIsSharedWhereItCanBe) {
  const auto one = [&](const std::string& extra_sets) {
    const std::string text = "[sweep]\ncase = \"" POLLEN_SOURCE_DIR
                             "/cases/demo.toml\"\nset = [\"grid.cells=[25, 10, 10]\"" +
                             extra_sets + "]\n[axes.k]\nkey = \"contact.k_n\"\nvalues = [4.0]\n";
    return make_variants(read_sweep_file(write("h.toml", text))).front();
  };
  const Variant plain = one("");
  EXPECT_EQ(one(", \"results.centre_of_mass=true\"").hash, plain.hash);
  EXPECT_NE(one(", \"contact.friction=0.2\"").hash, plain.hash);
  EXPECT_EQ(one(", \"contact.friction=0.2\"").gas_hash, plain.gas_hash);  // particles only
  EXPECT_NE(one(", \"gas.viscosity=3e-5\"").gas_hash, plain.gas_hash);
  EXPECT_NE(one(", \"gas.establish.dt=0.002\"").gas_hash, plain.gas_hash);
  EXPECT_TRUE(one(", \"coupling.initial_gas=\\\"at_rest\\\"\"").gas_hash.empty());
  EXPECT_FALSE(plain.gas_hash.empty());
}

TEST(SweepTable, CsvFieldsQuotedWhereNeeded) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

// Rows of different time steps land in the same column (docs/sweeps.md).
TEST(SweepTable, RunoutRowsNamedByTheirNominalTime) {
  EXPECT_EQ(runout_column("0.000000", 0.01), "R_out@0");
  EXPECT_EQ(runout_column("0.100000", 0.1), "R_out@0.1");
  EXPECT_EQ(runout_column("0.010008", 0.01), "R_out@0.01");   // the first step past 0.01 s
  EXPECT_EQ(runout_column("0.049982", 0.01), "R_out@0.05");   // the last step, short of t_end
  EXPECT_EQ(runout_column("0.055000", 0.01), "R_out@0.055");  // a t_end between intervals
  EXPECT_EQ(runout_column("0.300000", 0.0), "R_out@0.3");     // no interval known
}

}  // namespace
}  // namespace pollen::sweep
