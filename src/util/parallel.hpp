#pragma once
// The one gateway to oneTBB's parallel loops. Besides forwarding, it tells ThreadSanitizer
// about the fork and join of each loop: Debian's libtbb is not instrumented, so without these
// annotations TSan cannot see that a loop's tasks start after, and end before, the code
// around the loop, and reports every read of data written before the loop as a race.
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace pollen {

namespace detail {
inline void fork_join_release([[maybe_unused]] void* sync) {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(sync);
#endif
}
inline void fork_join_acquire([[maybe_unused]] void* sync) {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(sync);
#endif
}
}  // namespace detail

// The sync object is static, so a task can acquire it before it reads anything of the loop's
// closure (whose captures live on the forking thread's stack). `partitioner`: oneTBB's, e.g.
// tbb::static_partitioner, which gives each thread the same share of the range in every call.
template <class Range, class Body, class Partitioner>
void parallel_for(const Range& range, const Body& body, const Partitioner& partitioner) {
  static char sync = 0;
  detail::fork_join_release(&sync);
  tbb::parallel_for(
      range,
      [&body](const Range& sub) {
        detail::fork_join_acquire(&sync);
        body(sub);
        detail::fork_join_release(&sync);
      },
      partitioner);
  detail::fork_join_acquire(&sync);
}
template <class Range, class Body>
void parallel_for(const Range& range, const Body& body) {
  pollen::parallel_for(range, body, tbb::auto_partitioner{});
}

template <class Range, class Value, class Body, class Join>
Value parallel_reduce(const Range& range, const Value& identity, const Body& body,
                      const Join& join) {
  static char sync = 0;
  detail::fork_join_release(&sync);
  Value result = tbb::parallel_reduce(
      range, identity,
      [&body](const Range& sub, Value acc) {
        detail::fork_join_acquire(&sync);
        Value out = body(sub, acc);
        detail::fork_join_release(&sync);
        return out;
      },
      [&join](Value a, Value b) {
        detail::fork_join_acquire(&sync);
        Value out = join(a, b);
        detail::fork_join_release(&sync);
        return out;
      });
  detail::fork_join_acquire(&sync);
  return result;
}

}  // namespace pollen
