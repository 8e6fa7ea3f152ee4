// A flat name -> id index (open addressing, linear probing) for the model's and the validation's
// name lookups: one array of 8-byte slots, no allocation per name. At 10^5 nodes the node-based
// std::unordered_map spent most of a load in per-name allocations and cache misses; slots that
// held a view of their key (24 bytes) made the four indices of a load touch 36 MiB at 10^5 nodes
// (166,662 arcs of the table chain), a third of its page faults.
//
// A slot holds the name's hash and the caller's value, not the name: the caller owns the names
// and passes `key_of`, a function from a stored value to the name stored with it (for example
// the name of node `value`). Values are >= 0 (a negative value marks an empty slot); a caller
// may change a stored value (e.g. set a flag bit) as long as key_of still maps it to its name.
#ifndef CONCHRC_PLANNING_NAME_INDEX_H_
#define CONCHRC_PLANNING_NAME_INDEX_H_

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "planning/huge_page_allocator.h"

namespace conchrc::planning {

class NameIndex {
 public:
  // Room for `count` names without growing.
  void Reserve(std::size_t count);
  void Clear();
  std::size_t size() const { return size_; }
  // Adds `offset` to every stored value (an index of positions becomes one of ids that start at
  // `offset`). The caller's key_of must map the new values to the same names. Precondition: the
  // values stay >= 0.
  void Shift(std::int32_t offset);
  // Inserts (name, value) unless name is present; returns the stored value's address (the new or
  // the existing one) and whether it was inserted. The address is valid until the next insert.
  // Precondition: value >= 0.
  template <typename KeyOf>
  std::pair<std::int32_t*, bool> Emplace(std::string_view name, std::int32_t value,
                                         const KeyOf& key_of);
  // The value stored for name, or nullptr.
  template <typename KeyOf>
  const std::int32_t* Find(std::string_view name, const KeyOf& key_of) const;

  // The same with name's hash computed beforehand (hash == Hash(name)), for callers that look
  // many names up in sequence and Prefetch their slots a few lookups ahead: at 10^5 names the
  // index is megabytes and each lookup's first slot is a cache miss, which then overlap.
  static std::uint32_t Hash(std::string_view name) { return HashOf(name); }
  void Prefetch(std::uint32_t hash) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[hash & (slots_.size() - 1)]);
  }
  // The value in hash's first slot (whatever name it holds), or -1: for prefetching the storage
  // of the name a lookup will compare with.
  std::int32_t FirstValue(std::uint32_t hash) const {
    return slots_.empty() ? -1 : slots_[hash & (slots_.size() - 1)].value;
  }
  template <typename KeyOf>
  std::pair<std::int32_t*, bool> Emplace(std::string_view name, std::uint32_t hash,
                                         std::int32_t value, const KeyOf& key_of);
  template <typename KeyOf>
  const std::int32_t* Find(std::string_view name, std::uint32_t hash, const KeyOf& key_of) const;

 private:
  struct Slot {
    std::uint32_t hash = 0;
    std::int32_t value = -1;  // < 0: empty
  };
  static std::uint32_t HashOf(std::string_view name);
  template <typename KeyOf>
  std::size_t SlotOf(std::string_view name, std::uint32_t hash, const KeyOf& key_of) const;
  void Grow(std::size_t capacity);
  HugeVector<Slot> slots_;  // size a power of two (or 0), at most half full
  std::size_t size_ = 0;
};

template <typename KeyOf>
std::size_t NameIndex::SlotOf(std::string_view name, std::uint32_t hash,
                              const KeyOf& key_of) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = hash & mask;
  while (slots_[i].value >= 0 &&
         !(slots_[i].hash == hash && std::string_view(key_of(slots_[i].value)) == name))
    i = (i + 1) & mask;
  return i;
}

template <typename KeyOf>
std::pair<std::int32_t*, bool> NameIndex::Emplace(std::string_view name, std::int32_t value,
                                                  const KeyOf& key_of) {
  return Emplace(name, HashOf(name), value, key_of);
}

template <typename KeyOf>
std::pair<std::int32_t*, bool> NameIndex::Emplace(std::string_view name, std::uint32_t hash,
                                                  std::int32_t value, const KeyOf& key_of) {
  if (2 * (size_ + 1) > slots_.size()) Grow(slots_.empty() ? 16 : 2 * slots_.size());
  Slot& slot = slots_[SlotOf(name, hash, key_of)];
  if (slot.value >= 0) return {&slot.value, false};
  slot.hash = hash;
  slot.value = value;
  ++size_;
  return {&slot.value, true};
}

template <typename KeyOf>
const std::int32_t* NameIndex::Find(std::string_view name, const KeyOf& key_of) const {
  return Find(name, HashOf(name), key_of);
}

template <typename KeyOf>
const std::int32_t* NameIndex::Find(std::string_view name, std::uint32_t hash,
                                    const KeyOf& key_of) const {
  if (slots_.empty()) return nullptr;
  const Slot& slot = slots_[SlotOf(name, hash, key_of)];
  return slot.value < 0 ? nullptr : &slot.value;
}

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_NAME_INDEX_H_
