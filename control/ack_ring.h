// A fixed-capacity FIFO of acknowledgements for code that runs inside the physics step: pushing
// never allocates; when it is full (the caller stopped polling) the oldest entry is dropped to
// make room, so the newest acknowledgements survive. Used by the execution manager and the
// operator model for the acknowledgements their callers poll between steps.
#ifndef CONCHRC_CONTROL_ACK_RING_H_
#define CONCHRC_CONTROL_ACK_RING_H_

#include <array>
#include <cstddef>
#include <optional>

namespace conchrc::control {

template <typename T, std::size_t Capacity>
class AckRing {
  static_assert(Capacity > 0, "an AckRing holds at least one entry");

 public:
  // Appends `value`, dropping the oldest entry when full. Does not allocate.
  void Push(const T& value) {
    if (size_ == Capacity) {
      head_ = (head_ + 1) % Capacity;
      --size_;
    }
    items_[(head_ + size_) % Capacity] = value;
    ++size_;
  }
  // Removes and returns the oldest entry; nullopt when empty. Does not allocate.
  std::optional<T> Pop() {
    if (size_ == 0) return std::nullopt;
    const T value = items_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return value;
  }
  void Clear() { head_ = size_ = 0; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  std::array<T, Capacity> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_ACK_RING_H_
