#include "planning/slack_tree.h"

#include <algorithm>

namespace conchrc::planning {

void SlackTree::Build(const std::vector<std::pair<std::int64_t, std::int64_t>>& keys) {
  slots_ = keys.size();
  leaves_ = 1;
  while (leaves_ < slots_) leaves_ *= 2;
  below_.assign(2 * leaves_, kNoSlack);
  above_.assign(2 * leaves_, kNoSlack);
  shift_.assign(2 * leaves_, 0);
  for (std::size_t k = 0; k < slots_; ++k) {
    below_[leaves_ + k] = keys[k].first;
    above_[leaves_ + k] = keys[k].second;
  }
  for (std::size_t v = leaves_ - 1; v >= 1; --v) Pull(v);
}

void SlackTree::Pull(std::size_t v) {
  below_[v] = std::min(below_[2 * v], below_[2 * v + 1]) - shift_[v];
  above_[v] = std::min(above_[2 * v], above_[2 * v + 1]) + shift_[v];
}

void SlackTree::Assign(std::size_t k, std::int64_t below, std::int64_t above) {
  std::int64_t shift = 0;  // the ancestors' shifts, which the leaf's stored keys do not include
  for (std::size_t v = (leaves_ + k) / 2; v >= 1; v /= 2) shift += shift_[v];
  std::size_t v = leaves_ + k;
  below_[v] = below + shift;
  above_[v] = above - shift;
  for (v /= 2; v >= 1; v /= 2) Pull(v);
}

void SlackTree::Shift(std::size_t from, std::size_t to, std::int64_t delta) {
  if (from < to && delta != 0) Shift(1, 0, leaves_, from, to, delta);
}

void SlackTree::Shift(std::size_t v, std::size_t lo, std::size_t hi, std::size_t from,
                      std::size_t to, std::int64_t delta) {
  if (to <= lo || hi <= from) return;
  if (from <= lo && hi <= to) {
    shift_[v] += delta;
    below_[v] -= delta;
    above_[v] += delta;
    return;
  }
  const std::size_t mid = (lo + hi) / 2;
  Shift(2 * v, lo, mid, from, to, delta);
  Shift(2 * v + 1, mid, hi, from, to, delta);
  Pull(v);
}

std::size_t SlackTree::FirstNegative(std::size_t from, std::size_t to) const {
  if (from >= to) return to;
  const std::size_t k = FirstNegative(1, 0, leaves_, from, to, 0);
  return k < to ? k : to;
}

// `shift`: the shifts of v's strict ancestors (v's keys are below_[v] - shift, above_[v] + shift).
std::size_t SlackTree::FirstNegative(std::size_t v, std::size_t lo, std::size_t hi,
                                     std::size_t from, std::size_t to, std::int64_t shift) const {
  if (to <= lo || hi <= from) return to;
  if (below_[v] - shift >= 0 && above_[v] + shift >= 0) return to;
  if (hi - lo == 1) return lo;
  const std::size_t mid = (lo + hi) / 2;
  const std::size_t left = FirstNegative(2 * v, lo, mid, from, to, shift + shift_[v]);
  if (left < to) return left;
  return FirstNegative(2 * v + 1, mid, hi, from, to, shift + shift_[v]);
}

std::pair<std::int64_t, std::int64_t> SlackTree::Keys(std::size_t k) const {
  std::int64_t shift = 0;
  for (std::size_t v = (leaves_ + k) / 2; v >= 1; v /= 2) shift += shift_[v];
  return {below_[leaves_ + k] - shift, above_[leaves_ + k] + shift};
}

std::size_t SlackTree::MemoryBytes() const {
  return (below_.capacity() + above_.capacity() + shift_.capacity()) * sizeof(std::int64_t);
}

}  // namespace conchrc::planning
