#include "src/sweep/variants.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "src/io/case_file.hpp"
#include "src/io/coupled_case.hpp"
#include "src/io/dem_case.hpp"

namespace pollen::sweep {

namespace {

// The axes as groups that vary as one (an axis and those zipped with it, in file order), the
// groups in the order of their first axis.
std::vector<std::vector<std::size_t>> zip_groups(const std::vector<Axis>& axes) {
  std::vector<std::size_t> root(axes.size());
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&](std::size_t a) {
    while (root[a] != a) a = root[a] = root[root[a]];
    return a;
  };
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].zip_with.empty()) continue;
    for (std::size_t b = 0; b < axes.size(); ++b)
      if (axes[b].name == axes[a].zip_with) {
        const std::size_t ra = find(a), rb = find(b);
        root[std::max(ra, rb)] = std::min(ra, rb);
      }
  }
  std::vector<std::vector<std::size_t>> groups;
  std::vector<long> group_of(axes.size(), -1);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::size_t r = find(a);
    if (group_of[r] < 0) {
      group_of[r] = long(groups.size());
      groups.emplace_back();
    }
    groups[std::size_t(group_of[r])].push_back(a);
  }
  return groups;
}

std::string describe(const SweepFile& s, const std::vector<std::string>& values) {
  std::string text;
  for (std::size_t a = 0; a < s.axes.size(); ++a)
    text += fmt::format("{}{}={}", a ? ", " : "", s.axes[a].name, values[a]);
  return text;
}

// Reads the variant's case as `pollen run` would and fills in what the sweep needs of it.
void resolve(const SweepFile& s, const CaseFile& base, Variant& v) {
  CaseFile f = base;
  for (const auto& set : v.sets) f.set(set);
  run::check_case_file(f);
  v.kind = run::case_kind(f);
  v.hash = short_hash(f.resolved_toml_without({"results"}));
  std::string name;
  for (std::size_t a = 0; a < s.axes.size(); ++a)
    name += fmt::format("{}{}={}", a ? "_" : "", s.axes[a].name, name_piece(v.values[a]));
  // A folder name is at most 255 bytes (NAME_MAX on Linux and the usual file systems): a
  // long list of axes is cut there, the hash keeps the names distinct, and results.csv and
  // variant.json hold every value.
  const std::size_t room = 255 - 1 - v.hash.size();
  if (name.size() > room) name.resize(room);
  v.name = name + "-" + v.hash;
  v.steps = 1;
  if (v.kind == run::CaseKind::gas) return;
  CaseFile again = base;  // read once more for the values the check does not return
  for (const auto& set : v.sets) again.set(set);
  if (v.kind == run::CaseKind::coupled) {
    const auto c = coupling::read_coupled_case(again);
    v.steps = std::max<std::uint64_t>(1, std::llround(c.dem.t_end / c.dem.config.dt));
    if (c.initial_gas == coupling::InitialGas::established) {
      v.gas_key = coupling::established_gas_key(again, c);
      v.gas_hash = short_hash(v.gas_key);
    }
  } else {
    const auto d = read_dem_run_case(again);
    v.steps = std::max<std::uint64_t>(1, std::llround(d.t_end / d.config.dt));
  }
}

}  // namespace

std::string short_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis and prime (Fowler, Noll, Vo)
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:08x}", h & 0xffffffffull);
}

std::string name_piece(const std::string& toml_value) {
  std::string piece;
  for (const char c : toml_value) {
    if (c == '"' || c == '\'' || c == ' ') continue;
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '+' || c == '-';
    piece += keep ? c : '_';
  }
  return piece.substr(0, 40);
}

std::vector<Variant> make_variants(const SweepFile& s) {
  const CaseFile base = CaseFile::load(s.case_path.string());
  const auto groups = zip_groups(s.axes);
  std::size_t total = 1;
  for (const auto& g : groups) total *= s.axes[g.front()].values.size();
  std::vector<Variant> variants(total);
  for (std::size_t n = 0; n < total; ++n) {
    Variant& v = variants[n];
    v.index = n;
    v.values.resize(s.axes.size());
    // Mixed radix, the last group fastest.
    std::size_t rest = n;
    for (std::size_t g = groups.size(); g-- > 0;) {
      const std::size_t count = s.axes[groups[g].front()].values.size();
      const std::size_t i = rest % count;
      rest /= count;
      for (const std::size_t a : groups[g]) v.values[a] = s.axes[a].values[i];
    }
    v.sets = s.sets;
    for (std::size_t a = 0; a < s.axes.size(); ++a)
      v.sets.push_back(s.axes[a].key + "=" + v.values[a]);
    try {
      resolve(s, base, v);
    } catch (const CaseError& e) {
      throw CaseError(fmt::format("{}: variant {} ({}): {}", s.path.string(), n,
                                  describe(s, v.values), e.what()));
    }
  }
  return variants;
}

}  // namespace pollen::sweep
