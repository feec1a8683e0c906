#include "src/dem/neighbour_list.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <utility>

#include "src/util/parallel.hpp"

namespace pollen {

std::size_t NeighbourList::bytes() const {
  return offsets.capacity() * 4 + partner.capacity() * 4 +
         (xi_x.capacity() + xi_y.capacity() + xi_z.capacity()) * 4 + has_lower.capacity() +
         (active.capacity() + receivers.capacity() + clearance.capacity()) * 4;
}

std::size_t NeighbourList::find(std::uint32_t i, std::uint32_t j, double& sign) const {
  const auto n = static_cast<std::uint32_t>(particles());
  sign = 1.0;
  if (j < n && j < i) {
    std::swap(i, j);
    sign = -1.0;
  }
  for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s)
    if (partner[s] == j) return s;
  return slots();
}

void NeighbourList::clear_history() {
  std::fill(xi_x.begin(), xi_x.end(), 0.0f);
  std::fill(xi_y.begin(), xi_y.end(), 0.0f);
  std::fill(xi_z.begin(), xi_z.end(), 0.0f);
}

namespace {
constexpr std::size_t kCellsPerChunk = 512;
constexpr std::size_t kParticlesPerChunk = 1 << 15;

// An exclusive prefix sum of count(i) over [0, n) in parallel, in two phases, so that a
// caller can size its output in between: chunk_totals() sums count over fixed chunks of
// particles and leaves in `totals` each chunk's start (returns the total); emit_scan() then
// calls emit(i, sum before i) for every i, also where count(i) is 0 (count(i) is read before
// emit, which may overwrite what count reads). The same result for any thread count.
template <class Count>
std::size_t chunk_totals(std::size_t n, std::vector<std::uint32_t>& totals, const Count& count) {
  const std::size_t chunks = (n + kParticlesPerChunk - 1) / kParticlesPerChunk;
  totals.assign(chunks + 1, 0);
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t ch = r.begin(); ch != r.end(); ++ch) {
      const std::size_t e = std::min(n, (ch + 1) * kParticlesPerChunk);
      std::uint32_t sum = 0;
      for (std::size_t i = ch * kParticlesPerChunk; i < e; ++i) sum += count(i);
      totals[ch + 1] = sum;
    }
  });
  for (std::size_t ch = 0; ch < chunks; ++ch) totals[ch + 1] += totals[ch];
  return totals[chunks];
}
template <class Count, class Emit>
void emit_scan(std::size_t n, const std::vector<std::uint32_t>& totals, const Count& count,
               const Emit& emit) {
  const std::size_t chunks = totals.size() - 1;
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t ch = r.begin(); ch != r.end(); ++ch) {
      const std::size_t e = std::min(n, (ch + 1) * kParticlesPerChunk);
      std::uint32_t at = totals[ch];
      for (std::size_t i = ch * kParticlesPerChunk; i < e; ++i) {
        const std::uint32_t c = count(i);
        emit(i, at);
        at += c;
      }
    }
  });
}

// Appends to `partners` the neighbours j > i of particle i found in the given rows, then its
// walls.
// Walls are looked for only in the grid's outermost cells: a cell is at least 2 r_max + skin
// wide, so a particle of any inner cell is farther than r + skin from every wall.
void find_partners(const ParticleStore& p, std::uint32_t i, const CellList::RowCursor::Range* rows,
                   unsigned row_count, bool near_walls, const BoxWalls& walls, double skin,
                   std::vector<std::uint32_t>& partners, std::uint32_t n) {
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
  const double r_i = p.radius[i], reach_i = r_i + skin;
  for (unsigned r = 0; r < row_count; ++r) {
    for (std::uint32_t j = rows[r].begin; j < rows[r].end; ++j) {
      const double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
      // (r_i + r_j) + skin: the same bits whichever particle is the owner.
      const double reach = (r_i + double(p.radius[j])) + skin;
      if (dx * dx + dy * dy + dz * dz < reach * reach && j > i) partners.push_back(j);
    }
  }
  if (!near_walls) return;
  const double pos[3] = {xi, yi, zi};
  for (unsigned w = 0; w < BoxWalls::kCount; ++w) {
    // Over an outlet the wall is missing; near its rim it is kept (the particle may move onto
    // the wall within the skin before the next build).
    if (walls.gap(w, pos[BoxWalls::axis(w)]) < reach_i &&
        (walls.openings.empty() || !walls.open_at(w, pos, skin)))
      partners.push_back(n + w);
  }
}
// Each old pair with history moves to the list of its new lower index, negated if the order
// of the two flipped. Pairs are unique, so every new slot is written at most once.
void carry_history(const NeighbourList& old, const std::vector<std::uint32_t>& new_of_old,
                   NeighbourList& out) {
  const auto n = static_cast<std::uint32_t>(out.particles());
  const auto n_old = static_cast<std::uint32_t>(old.particles());
  if (n_old == 0 || new_of_old.empty()) return;
  parallel_for(tbb::blocked_range<std::uint32_t>(0, n_old, 4096), [&](const auto& r) {
    for (std::uint32_t o = r.begin(); o != r.end(); ++o) {
      const std::uint32_t a = new_of_old[o];
      if (a == kRemoved) continue;
      for (std::uint32_t t = old.offsets[o]; t < old.offsets[o + 1]; ++t) {
        if (old.xi_x[t] == 0.0f && old.xi_y[t] == 0.0f && old.xi_z[t] == 0.0f) continue;
        const std::uint32_t q_old = old.partner[t];
        std::uint32_t owner = a, q;
        float sign = 1.0f;
        if (q_old < n_old) {
          q = new_of_old[q_old];
          if (q == kRemoved) continue;
          if (q < a) {
            owner = q;
            q = a;
            sign = -1.0f;
          }
        } else {
          q = n + (q_old - n_old);  // walls keep their number
        }
        for (std::uint32_t s = out.offsets[owner]; s < out.offsets[owner + 1]; ++s) {
          if (out.partner[s] == q) {
            out.xi_x[s] = sign * old.xi_x[t];
            out.xi_y[s] = sign * old.xi_y[t];
            out.xi_z[s] = sign * old.xi_z[t];
            break;
          }
        }
      }
    }
  });
}

// NeighbourList::clearance, after the history is in place. The gaps are computed in double
// and stored rounded towards -infinity, so a stored clearance never exceeds the gap.
void set_clearance(const ParticleStore& p, const BoxWalls& walls, NeighbourList& out) {
  const auto n = static_cast<std::uint32_t>(out.particles());
  out.clearance.clear();
  if (out.clearance.capacity() > 2 * out.active.size()) out.clearance.shrink_to_fit();
  out.clearance.resize(out.active.size());
  parallel_for(tbb::blocked_range<std::size_t>(0, out.active.size(), 4096), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::uint32_t i = out.active[k];
      const double pos[3] = {p.x[i], p.y[i], p.z[i]};
      const double r_i = p.radius[i];
      double gap = std::numeric_limits<double>::infinity();
      for (std::uint32_t s = out.offsets[i]; s < out.offsets[i + 1]; ++s) {
        if (out.xi_x[s] != 0.0f || out.xi_y[s] != 0.0f || out.xi_z[s] != 0.0f) {
          gap = -std::numeric_limits<double>::infinity();
          break;
        }
        const std::uint32_t j = out.partner[s];
        if (j < n) {
          const double dx = pos[0] - p.x[j], dy = pos[1] - p.y[j], dz = pos[2] - p.z[j];
          gap = std::min(gap, std::sqrt(dx * dx + dy * dy + dz * dz) - (r_i + double(p.radius[j])));
        } else {  // the plane, also over an opening (a smaller gap is safe)
          const unsigned w = j - n;
          gap = std::min(gap, walls.gap(w, pos[BoxWalls::axis(w)]) - r_i);
        }
      }
      auto c = static_cast<float>(gap);
      if (double(c) > gap) c = std::nextafter(c, -std::numeric_limits<float>::infinity());
      out.clearance[k] = c;
    }
  });
  out.max_clearance = parallel_reduce(
      tbb::blocked_range<std::size_t>(0, out.clearance.size(), 1 << 14),
      -std::numeric_limits<float>::infinity(),
      [&](const auto& r, float m) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) m = std::max(m, out.clearance[k]);
        return m;
      },
      [](float a, float b) { return std::max(a, b); });
}
}  // namespace

void build_neighbour_list(const ParticleStore& p, const CellList& cells, const BoxWalls& walls,
                          double skin, const NeighbourList& old,
                          const std::vector<std::uint32_t>& old_of_new,
                          const std::vector<std::uint32_t>& new_of_old, NeighbourList& out,
                          NeighbourBuildScratch& scratch) {
  const auto n = static_cast<std::uint32_t>(cells.live_count());
  const std::size_t n_cells = cells.occupied_cells();
  const std::size_t chunks = (n_cells + kCellsPerChunk - 1) / kCellsPerChunk;
  scratch.chunk_partners.resize(chunks);
  out.offsets.resize(std::size_t{n} + 1);  // each written below: pass 1 (counts), the scan
  out.has_lower.resize(n);

  // Pass 1: partners per chunk of cells (each chunk's particles are contiguous).
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    std::array<CellList::RowCursor::Range, 9> rows;
    for (std::size_t ch = r.begin(); ch != r.end(); ++ch) {
      auto& partners = scratch.chunk_partners[ch];
      partners.clear();
      const std::size_t c_end = std::min(n_cells, (ch + 1) * kCellsPerChunk);
      CellList::RowCursor cursor(cells, ch * kCellsPerChunk);
      for (std::size_t c = ch * kCellsPerChunk; c < c_end; ++c) {
        const unsigned row_count = cursor.rows(c, rows, /*upper_only=*/true);
        const bool near_walls = cursor.last_on_grid_face();
        for (std::uint32_t i = cells.cell_begin(c); i < cells.cell_end(c); ++i) {
          const std::size_t before = partners.size();
          find_partners(p, i, rows.data(), row_count, near_walls, walls, skin, partners, n);
          out.offsets[i] = static_cast<std::uint32_t>(partners.size() - before);  // the count
        }
      }
    }
  });
  // Exact sizes (memory per particle is a budget): counted first. The active list, then the
  // offsets (each count becomes its start, in place).
  const auto owns = [&](std::size_t i) { return out.offsets[i] > 0; };
  const std::size_t n_active = chunk_totals(n, scratch.chunk_totals, owns);
  out.active.clear();
  if (out.active.capacity() > 2 * n_active) out.active.shrink_to_fit();
  out.active.resize(n_active);
  emit_scan(n, scratch.chunk_totals, owns, [&](std::size_t i, std::uint32_t at) {
    if (out.offsets[i] > 0) out.active[at] = static_cast<std::uint32_t>(i);
  });
  const auto slot_count = [&](std::size_t i) { return out.offsets[i]; };
  out.offsets[n] = static_cast<std::uint32_t>(chunk_totals(n, scratch.chunk_totals, slot_count));
  emit_scan(n, scratch.chunk_totals, slot_count,
            [&](std::size_t i, std::uint32_t at) { out.offsets[i] = at; });
  const std::size_t slots = out.offsets[n];
  out.partner.resize(slots);
  out.xi_x.resize(slots);
  out.xi_y.resize(slots);
  out.xi_z.resize(slots);

  // Pass 2: copy partners into place (the history follows at the end, carry_history).
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t ch = r.begin(); ch != r.end(); ++ch) {
      const auto& partners = scratch.chunk_partners[ch];
      if (partners.empty()) continue;
      const std::uint32_t first = cells.cell_begin(ch * kCellsPerChunk);
      std::copy(partners.begin(), partners.end(), out.partner.begin() + out.offsets[first]);
    }
  });
  // Receivers: every partner of some lower list. Several lists may flag the same particle;
  // relaxed atomic stores of the same value 1, so the result does not depend on the order.
  std::fill(out.has_lower.begin(), out.has_lower.end(), std::uint8_t{0});
  parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 4096), [&](const auto& r) {
    for (std::uint32_t i = r.begin(); i != r.end(); ++i)
      for (std::uint32_t s = out.offsets[i]; s < out.offsets[i + 1] && out.partner[s] < n; ++s)
        std::atomic_ref<std::uint8_t>(out.has_lower[out.partner[s]])
            .store(1, std::memory_order_relaxed);
  });
  const auto receives = [&](std::size_t i) { return out.has_lower[i]; };
  const std::size_t n_receivers = chunk_totals(n, scratch.chunk_totals, receives);
  out.receivers.clear();
  if (out.receivers.capacity() > 2 * n_receivers) out.receivers.shrink_to_fit();
  out.receivers.resize(n_receivers);
  emit_scan(n, scratch.chunk_totals, receives, [&](std::size_t i, std::uint32_t at) {
    if (out.has_lower[i]) out.receivers[at] = static_cast<std::uint32_t>(i);
  });

  out.max_span = parallel_reduce(
      tbb::blocked_range<std::uint32_t>(0, n, 4096), std::uint32_t{0},
      [&](const auto& r, std::uint32_t span) {
        for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
          const std::uint32_t s_begin = out.offsets[i], s_end = out.offsets[i + 1];
          std::fill(out.xi_x.begin() + s_begin, out.xi_x.begin() + s_end, 0.0f);
          std::fill(out.xi_y.begin() + s_begin, out.xi_y.begin() + s_end, 0.0f);
          std::fill(out.xi_z.begin() + s_begin, out.xi_z.begin() + s_end, 0.0f);
          for (std::uint32_t s = s_begin; s < s_end && out.partner[s] < n; ++s)
            span = std::max(span, out.partner[s] - i);
        }
        return span;
      },
      [](std::uint32_t a, std::uint32_t b) { return std::max(a, b); });
  (void)old_of_new;  // the carry-over walks the old list and needs only new_of_old
  const auto [r_min, r_max] = parallel_reduce(
      tbb::blocked_range<std::uint32_t>(0, n, 1 << 14),
      std::pair<float, float>{std::numeric_limits<float>::max(), 0.0f},
      [&](const auto& r, std::pair<float, float> m) {
        for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
          m.first = std::min(m.first, p.radius[i]);
          m.second = std::max(m.second, p.radius[i]);
        }
        return m;
      },
      [](auto a, auto b) {
        return std::pair<float, float>{std::min(a.first, b.first), std::max(a.second, b.second)};
      });
  out.uniform_radius = n > 0 && r_min == r_max;
  carry_history(old, new_of_old, out);
  set_clearance(p, walls, out);
}

}  // namespace pollen
