// A flat name -> id index (open addressing, linear probing) for the model's and the validation's
// name lookups: one array, no allocation per name. At 10^5 nodes the node-based
// std::unordered_map spent most of a load in per-name allocations and cache misses.
//
// Keys are views: the caller keeps the named strings alive and unmoved while the index is used
// (the model's node and arc names; a spec's names during its validation).
#ifndef CONCHRC_PLANNING_NAME_INDEX_H_
#define CONCHRC_PLANNING_NAME_INDEX_H_

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace conchrc::planning {

class NameIndex {
 public:
  // Room for `count` names without growing.
  void Reserve(std::size_t count);
  void Clear();
  std::size_t size() const { return size_; }
  // Inserts (name, value) unless name is present; returns the stored value's address (the new or
  // the existing one) and whether it was inserted. The address is valid until the next insert.
  std::pair<std::int32_t*, bool> Emplace(std::string_view name, std::int32_t value);
  // The value stored for name, or nullptr.
  const std::int32_t* Find(std::string_view name) const;

 private:
  struct Slot {
    const char* data = nullptr;  // nullptr: empty
    std::uint32_t length = 0;
    std::uint32_t hash = 0;
    std::int32_t value = 0;
  };
  std::size_t SlotOf(std::string_view name, std::uint32_t hash) const;
  void Grow(std::size_t capacity);
  std::vector<Slot> slots_;  // size a power of two (or 0), at most half full
  std::size_t size_ = 0;
};

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_NAME_INDEX_H_
