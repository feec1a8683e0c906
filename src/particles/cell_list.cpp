#include "src/particles/cell_list.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "src/util/parallel.hpp"

namespace pollen {

CellGrid CellGrid::over_box(const BoxWalls& box, double cell_size) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("cell size must be positive");
  CellGrid g;
  g.inv_h = 1.0 / cell_size;
  std::array<std::uint64_t, 3> cells{};
  for (unsigned a = 0; a < 3; ++a) {
    const double extent = box.hi[a] - box.lo[a];
    cells[a] =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::floor(extent / cell_size)));
  }
  std::stable_sort(g.axis.begin(), g.axis.end(),
                   [&](unsigned a, unsigned b) { return cells[a] < cells[b]; });
  for (unsigned d = 0; d < 3; ++d) {
    g.dims[d] = cells[g.axis[d]];
    g.origin[d] = box.lo[g.axis[d]];
  }
  // Cells may be larger than cell_size (floor) but never smaller, so neighbours stay adjacent.
  if (g.cell_count() >= (std::uint64_t{1} << 62))
    throw std::invalid_argument("cell grid too large");
  return g;
}

unsigned CellGrid::key_bits() const {
  return static_cast<unsigned>(std::bit_width(cell_count()));
}

void CellList::sort(const CellGrid& grid, std::vector<std::uint64_t>& keys) {
  m_grid = grid;
  const std::size_t n = keys.size();
  m_order.resize(n);
  std::iota(m_order.begin(), m_order.end(), 0u);
  radix_sort(keys, m_order, grid.key_bits(), m_scratch);
  const std::uint64_t dead = grid.cell_count();
  m_live =
      static_cast<std::size_t>(std::lower_bound(keys.begin(), keys.end(), dead) - keys.begin());

  // Occupied cells: a cell starts where the key changes. Counted per fixed chunk, then filled,
  // so the arrays come out the same for any thread count.
  constexpr std::size_t kChunk = 1 << 14;
  const std::size_t chunks = (m_live + kChunk - 1) / kChunk;
  m_chunk_counts.assign(chunks + 1, 0);
  auto starts_cell = [&](std::size_t i) { return i == 0 || keys[i] != keys[i - 1]; };
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::uint32_t count = 0;
      const std::size_t e = std::min(m_live, (c + 1) * kChunk);
      for (std::size_t i = c * kChunk; i < e; ++i) count += starts_cell(i);
      m_chunk_counts[c + 1] = count;
    }
  });
  std::partial_sum(m_chunk_counts.begin(), m_chunk_counts.end(), m_chunk_counts.begin());
  const std::size_t cells = m_chunk_counts[chunks];
  m_cells = cells;
  // Every occupied cell's key is written below: only the sentinels need a value here.
  m_cell_key.resize(cells + kSentinels);
  std::fill(m_cell_key.begin() + cells, m_cell_key.end(), ~std::uint64_t{0});
  m_cell_begin.resize(cells + 1);
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::size_t out = m_chunk_counts[c];
      const std::size_t e = std::min(m_live, (c + 1) * kChunk);
      for (std::size_t i = c * kChunk; i < e; ++i) {
        if (starts_cell(i)) {
          m_cell_key[out] = keys[i];
          m_cell_begin[out] = static_cast<std::uint32_t>(i);
          ++out;
        }
      }
    }
  });
  m_cell_begin[cells] = static_cast<std::uint32_t>(m_live);
}

std::size_t CellList::bytes() const {
  return m_order.capacity() * 4 + m_cell_key.capacity() * 8 + m_cell_begin.capacity() * 4 +
         m_scratch.keys_tmp.capacity() * 8 + m_scratch.values_tmp.capacity() * 4;
}

namespace {
// Start key of neighbour row r (dz = r / 3 - 1, dy = r % 3 - 1) of the cell with key k and
// index ix along the fastest key dimension ("x" below), in signed arithmetic and without
// clamping in the other two. It never decreases as k grows (the x clamp subtracts at most the 1
// that the key step adds), which is what lets a cursor move only forward; rows outside the grid
// are skipped by the caller.
std::int64_t row_start(const CellGrid& g, std::uint64_t k, std::uint64_t ix, unsigned r) {
  const auto nx = static_cast<std::int64_t>(g.dims[0]);
  const auto nxy = nx * static_cast<std::int64_t>(g.dims[1]);
  const int dz = static_cast<int>(r / 3) - 1;
  const int dy = static_cast<int>(r % 3) - 1;
  return static_cast<std::int64_t>(k) + dz * nxy + dy * nx - (ix > 0 ? 1 : 0);
}
}  // namespace

CellList::RowCursor::RowCursor(const CellList& cells, std::size_t first_cell) : m_cells(cells) {
  // One binary search per row at the chunk's first cell; afterwards the cursors only advance.
  if (first_cell >= cells.occupied_cells()) return;
  const std::uint64_t k = cells.m_cell_key[first_cell];
  const std::uint64_t ix = k % cells.m_grid.dims[0];
  for (unsigned r = 0; r < 9; ++r) {
    const std::int64_t s = row_start(cells.m_grid, k, ix, r);
    const std::uint64_t start = s > 0 ? static_cast<std::uint64_t>(s) : 0;
    m_lo[r] =
        static_cast<std::size_t>(std::lower_bound(cells.m_cell_key.begin(),
                                                  cells.m_cell_key.begin() + cells.m_cells, start) -
                                 cells.m_cell_key.begin());
  }
}

unsigned CellList::RowCursor::rows(std::size_t c, std::array<Range, 9>& out, bool upper_only) {
  const auto& g = m_cells.m_grid;
  const std::uint64_t* keys = m_cells.m_cell_key.data();
  const std::uint64_t k = keys[c];
  // Two divisions per cell (64-bit division is slow: this loop used to do twelve).
  const std::uint64_t q = k / g.dims[0];
  const std::uint64_t ix = k - q * g.dims[0];
  const std::uint64_t iz_u = q / g.dims[1];
  const auto iy = static_cast<std::int64_t>(q - iz_u * g.dims[1]);
  const auto iz = static_cast<std::int64_t>(iz_u);
  const std::uint64_t row_cells = (ix > 0 ? 2 : 1) + (ix + 1 < g.dims[0] ? 1 : 0);
  const auto ny = static_cast<std::int64_t>(g.dims[1]), nz = static_cast<std::int64_t>(g.dims[2]);
  m_on_face = ix == 0 || ix + 1 >= g.dims[0] || iy == 0 || iy + 1 >= ny || iz == 0 || iz + 1 >= nz;
  unsigned count = 0;
  unsigned r = 0;
  if (upper_only) {
    // Rows 0-3 (dz = -1, or dz = 0 and dy = -1) hold only smaller keys. Of row 4, the cell's
    // own, only the cell and the next one can hold particles after the cell's: no cursor.
    const std::size_t hi = c + 1 + (ix + 1 < g.dims[0] && keys[c + 1] == k + 1);
    out[count++] = {m_cells.m_cell_begin[c], m_cells.m_cell_begin[hi]};
    r = 5;
  }
  for (; r < 9; ++r) {
    const std::int64_t s = row_start(g, k, ix, r);
    const std::uint64_t start = s > 0 ? static_cast<std::uint64_t>(s) : 0;
    // Between neighbouring cells a cursor mostly moves by 0 to 2. Keys ascend, so the move is
    // the count of keys below the row's start among the next four: four independent loads
    // (stepping one key at a time made each load wait for the one before: 4 % of a dilute
    // re-sort), then a loop for the rare long moves (a new row). The sentinels, larger than any
    // key, stop every scan.
    std::size_t lo = m_lo[r];
    for (;;) {
      const std::size_t below = std::size_t(keys[lo] < start) + std::size_t(keys[lo + 1] < start) +
                                std::size_t(keys[lo + 2] < start) +
                                std::size_t(keys[lo + 3] < start);
      lo += below;
      if (below < 4) break;
    }
    m_lo[r] = lo;
    const std::int64_t jy = iy + static_cast<int>(r % 3) - 1;
    const std::int64_t jz = iz + static_cast<int>(r / 3) - 1;
    if (jy < 0 || jz < 0 || jy >= ny || jz >= nz) continue;
    // A row holds at most 3 cells; keys ascend, so the count of keys <= last among the next
    // three is the row's length (branch-free).
    const std::uint64_t last = start + row_cells - 1;
    const std::size_t hi =
        lo + (keys[lo] <= last) + (keys[lo + 1] <= last) + (keys[lo + 2] <= last);
    if (hi > lo) out[count++] = {m_cells.m_cell_begin[lo], m_cells.m_cell_begin[hi]};
  }
  return count;
}

}  // namespace pollen
