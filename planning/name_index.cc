#include "planning/name_index.h"

#include <cstring>
#include <functional>

namespace conchrc::planning {
namespace {

std::uint32_t HashOf(std::string_view name) {
  const std::size_t h = std::hash<std::string_view>{}(name);
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

bool Same(const char* data, std::uint32_t length, std::string_view name) {
  return length == name.size() && (length == 0 || std::memcmp(data, name.data(), length) == 0);
}

// An empty name has a non-null marker so that it is not taken for an empty slot.
const char kEmptyName[] = "";

}  // namespace

void NameIndex::Reserve(std::size_t count) {
  std::size_t capacity = 16;
  while (capacity < 2 * count) capacity *= 2;
  if (capacity > slots_.size()) Grow(capacity);
}

void NameIndex::Clear() {
  slots_.clear();
  size_ = 0;
}

std::size_t NameIndex::SlotOf(std::string_view name, std::uint32_t hash) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = hash & mask;
  while (slots_[i].data != nullptr &&
         !(slots_[i].hash == hash && Same(slots_[i].data, slots_[i].length, name)))
    i = (i + 1) & mask;
  return i;
}

void NameIndex::Grow(std::size_t capacity) {
  std::vector<Slot> old = std::move(slots_);
  slots_.assign(capacity, Slot{});
  for (const Slot& slot : old) {
    if (slot.data == nullptr) continue;
    std::size_t i = slot.hash & (capacity - 1);
    while (slots_[i].data != nullptr) i = (i + 1) & (capacity - 1);
    slots_[i] = slot;
  }
}

std::pair<std::int32_t*, bool> NameIndex::Emplace(std::string_view name, std::int32_t value) {
  if (2 * (size_ + 1) > slots_.size()) Grow(slots_.empty() ? 16 : 2 * slots_.size());
  const std::uint32_t hash = HashOf(name);
  Slot& slot = slots_[SlotOf(name, hash)];
  if (slot.data != nullptr) return {&slot.value, false};
  slot.data = name.empty() ? kEmptyName : name.data();
  slot.length = static_cast<std::uint32_t>(name.size());
  slot.hash = hash;
  slot.value = value;
  ++size_;
  return {&slot.value, true};
}

const std::int32_t* NameIndex::Find(std::string_view name) const {
  if (slots_.empty()) return nullptr;
  const Slot& slot = slots_[SlotOf(name, HashOf(name))];
  return slot.data == nullptr ? nullptr : &slot.value;
}

}  // namespace conchrc::planning
