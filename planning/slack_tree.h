// Two integer keys per slot under range shifts, and the first slot where either is negative: the
// slack of the shift forest's partially attached nodes (cost_forest.h, "Slack").
//
// Why: a node attached to an input p that only some of its alternatives contain follows p's
// shifts exactly while those alternatives stay the cheapest. Slot k holds, for the k-th such node
// in the forest's Euler order, how far its path may still rise (`below`: a rise of s takes s
// off) and how far it may still fall (`above`: a fall of s takes s off); a shift of a whole
// subtree is one range update, and the nodes whose shift is no longer exact are exactly the slots
// of that range with a negative key, found in O(log m) each (m slots). Keys are exact 64-bit
// integers (cost units, cost_units.h); kNoSlack stands for "never": |shifts| summed over any
// slot's lifetime stay far below it (the engine's range check bounds every remaining cost by
// kMaxRemainingCost, about 2^52 units).
#ifndef CONCHRC_PLANNING_SLACK_TREE_H_
#define CONCHRC_PLANNING_SLACK_TREE_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace conchrc::planning {

class SlackTree {
 public:
  static constexpr std::int64_t kNoSlack = std::int64_t{1} << 62;

  // keys[k] = {below, above} of slot k.
  void Build(const std::vector<std::pair<std::int64_t, std::int64_t>>& keys);
  std::size_t size() const { return slots_; }
  // Sets slot k's keys (what they are now, whatever shifts came before).
  void Assign(std::size_t k, std::int64_t below, std::int64_t above);
  // The slots [from, to) rise by delta: below -= delta, above += delta.
  void Shift(std::size_t from, std::size_t to, std::int64_t delta);
  // The first slot in [from, to) with a negative key, or `to` when there is none.
  std::size_t FirstNegative(std::size_t from, std::size_t to) const;
  // The keys of slot k now (tests).
  std::pair<std::int64_t, std::int64_t> Keys(std::size_t k) const;
  std::size_t MemoryBytes() const;

 private:
  void Shift(std::size_t v, std::size_t lo, std::size_t hi, std::size_t from, std::size_t to,
             std::int64_t delta);
  std::size_t FirstNegative(std::size_t v, std::size_t lo, std::size_t hi, std::size_t from,
                            std::size_t to, std::int64_t shift) const;
  void Pull(std::size_t v);
  // A complete binary tree over `leaves_` (a power of two) slots, 1-based. Node v's minima include
  // the shifts applied to its whole range (shift_[v]) but not those of its ancestors.
  std::size_t slots_ = 0, leaves_ = 0;
  std::vector<std::int64_t> below_, above_, shift_;
};

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_SLACK_TREE_H_
