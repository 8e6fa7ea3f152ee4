// Broken internal invariants of the perception module: a message on stderr, then abort (bad
// user input is never one: it throws std::invalid_argument naming the file or key).
#ifndef CONCHRC_PERCEPTION_INVARIANT_H_
#define CONCHRC_PERCEPTION_INVARIANT_H_

#include <cstdio>
#include <cstdlib>

namespace conchrc::perception::internal {

inline void Demand(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "conchrc::perception: invariant failed: %s\n", what);
    std::abort();
  }
}

}  // namespace conchrc::perception::internal

#endif  // CONCHRC_PERCEPTION_INVARIANT_H_
