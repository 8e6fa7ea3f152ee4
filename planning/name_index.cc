#include "planning/name_index.h"

#include <functional>

namespace conchrc::planning {

std::uint32_t NameIndex::HashOf(std::string_view name) {
  const std::size_t h = std::hash<std::string_view>{}(name);
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

void NameIndex::Reserve(std::size_t count) {
  std::size_t capacity = 16;
  while (capacity < 2 * count) capacity *= 2;
  if (capacity > slots_.size()) Grow(capacity);
}

void NameIndex::Clear() {
  slots_.clear();
  size_ = 0;
}

void NameIndex::Shift(std::int32_t offset) {
  if (offset == 0) return;
  for (Slot& slot : slots_)
    if (slot.value >= 0) slot.value += offset;
}

// (the hashes are kept, so growing needs no key)
void NameIndex::Grow(std::size_t capacity) {
  HugeVector<Slot> old = std::move(slots_);
  slots_.assign(capacity, Slot{});
  for (const Slot& slot : old) {
    if (slot.value < 0) continue;
    std::size_t i = slot.hash & (capacity - 1);
    while (slots_[i].value >= 0) i = (i + 1) & (capacity - 1);
    slots_[i] = slot;
  }
}

}  // namespace conchrc::planning
