#pragma once
// Verlet neighbour list with contact history, in CSR form over the cell-sorted particles.
// Slot s of particle i holds a partner p = partner[s]: p < n is a particle, p >= n is box wall
// p - n. Partners come in ascending order, so the walls are last. Each particle pair appears
// once, in the list of its lower index (half list, j > i): the contact pass evaluates it once
// and gives the partner the opposite force (Newton's third law); every particle still sums its
// contributions in ascending partner order, so the result does not depend on the thread count
// (contact_pass.cpp).
//
// The list holds every partner closer than r_i + r_j + skin at build time; it stays valid
// until some particle may have moved skin / 2 (DemSystem tracks a bound on that).
//
// xi is the tangential spring stretch of the contact seen from the owner i (the partner's is
// -xi) [m], one per pair. It is float: the
// stretch needs precision relative to itself (its per-step increments in a resolved contact
// are above 1e-3 of it), not relative to the box as positions do.
#include <cstdint>
#include <limits>
#include <vector>

#include "src/dem/box_walls.hpp"
#include "src/particles/cell_list.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen {

struct NeighbourList {
  std::vector<std::uint32_t> offsets;  // size n + 1
  std::vector<std::uint32_t> partner;
  std::vector<float> xi_x, xi_y, xi_z;   // tangential spring stretch [m]
  std::vector<std::uint8_t> has_lower;   // 1: the particle is a partner in some lower list
  std::vector<std::uint32_t> active;     // particles with a list of their own, ascending
  std::vector<std::uint32_t> receivers;  // particles with has_lower, ascending
  // Per entry of `active`: the smallest gap [m] at the build between the particle and any of
  // its partners (surface to surface; to a wall's plane), or -infinity if some of its slots
  // carried tangential history into the build. Two particles that have each moved at most m
  // since the build are at least gap - 2 m apart, so while 2 m stays below its clearance a
  // particle has no contact of its own and no history to drop, and the contact pass passes it
  // by (in a suspension most particles with partners are in that state most of the time).
  std::vector<float> clearance;
  float max_clearance = -std::numeric_limits<float>::infinity();  // the largest clearance
  std::uint32_t max_span = 0;   // largest j - i over the particle pairs
  bool uniform_radius = false;  // every particle has the same radius

  /// Slot of the pair (i, j) (either order; j may be a wall n + w), or slots() if none;
  /// `sign` is +1 if the stored stretch is seen from i, -1 if from j.
  std::size_t find(std::uint32_t i, std::uint32_t j, double& sign) const;

  std::size_t particles() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t slots() const { return partner.size(); }
  std::size_t bytes() const;
  void clear_history();
};

// Partners found by one task of a list build. One line each: neighbouring chunks are filled by
// different threads (push_back writes the vector's end pointer per partner), which must not
// share a cache line.
struct alignas(64) PartnerChunk : std::vector<std::uint32_t> {};

/// Particles per task of a list build (a cell search or a candidate filter: the same chunks).
inline constexpr std::size_t kBuildChunk = 1024;

/// Candidate partners of every particle within a larger skin (the outer list of a two-level
/// Verlet list), in the order of NeighbourList::partner, without history. While no particle may
/// have moved more than (outer skin - skin) / 2 since it was built, it holds every pair closer
/// than r_i + r_j + skin, so the neighbour list can be rebuilt from it (filter_neighbour_list)
/// without re-sorting the particles or searching the cells.
///
/// The candidates stay in the buffers of the search that found them, one per chunk of
/// kBuildChunk particles (copying them into one array would hold them twice: memory per
/// particle is a budget).
struct CandidateList {
  std::vector<std::uint32_t> offsets;  // size n + 1: particle i's are slots [offsets[i], ...)
  std::vector<PartnerChunk> chunks;    // chunk c: the slots from offsets[c * kBuildChunk]
  std::size_t particles() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t slots() const { return offsets.empty() ? 0 : offsets.back(); }
  std::size_t bytes() const;
};

// Per chunk of a list build: its slots and owners (then, after pass 2, its first slot and
// first owner) and the largest span j - i of its particle pairs.
struct ChunkTally {
  std::uint32_t slots = 0, owners = 0, span = 0;
};

struct NeighbourBuildScratch {
  std::vector<PartnerChunk> chunk_partners;
  std::vector<ChunkTally> tallies;
  std::vector<std::uint32_t> chunk_totals;  // per chunk of particles, then summed
};

/// Builds `out` for the cell-sorted particles `p` (binned in `cells`), carrying the tangential
/// history over from `old`, the list of the previous particle order. `old_of_new[i]` is the
/// previous index of particle i; `new_of_old[o]` the new index of previous particle o, or
/// kRemoved. Pairs absent from `old` start with zero stretch.
inline constexpr std::uint32_t kRemoved = 0xffffffffu;
void build_neighbour_list(const ParticleStore& p, const CellList& cells, const BoxWalls& walls,
                          double skin, const NeighbourList& old,
                          const std::vector<std::uint32_t>& old_of_new,
                          const std::vector<std::uint32_t>& new_of_old, NeighbourList& out,
                          NeighbourBuildScratch& scratch);

/// The pairs of the cell-sorted particles closer than r_i + r_j + `skin` (walls: r + skin),
/// as candidates for filter_neighbour_list.
void build_candidates(const ParticleStore& p, const CellList& cells, const BoxWalls& walls,
                      double skin, CandidateList& out, NeighbourBuildScratch& scratch);

/// Builds `out` from the candidates within `skin`, exactly the list build_neighbour_list would
/// give for the same particle order. The history carries over from `old` as there;
/// `new_of_old` empty says that the particle order has not changed since `old` was built.
void filter_neighbour_list(const ParticleStore& p, const BoxWalls& walls, double skin,
                           const CandidateList& candidates, const NeighbourList& old,
                           const std::vector<std::uint32_t>& new_of_old, NeighbourList& out,
                           NeighbourBuildScratch& scratch);

}  // namespace pollen
