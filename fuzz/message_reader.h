// Reads the ROS messages of the bridge (bridge/ros_messages.h) out of a fuzzer's bytes, for the
// targets that feed them to the code which acts on them (robot_commands, robot_states; issue 20).
//
// Why not the wire format: roscpp deserialises a message before any of the project's code sees
// it, and what a well-formed message can hold (any lengths, any names, NaN, infinities, stamps
// far off) is exactly what these targets reach; the bytes are read so that a short input still
// makes a whole message. Each value takes a tag byte first:
// - numbers: tag < 96: a small value (the next byte as a signed offset / 16, so -8 .. 8);
//   tag < 160: the next 8 bytes as a raw IEEE double (any exponent, NaN payloads); else one of
//   the special values below (0, NaN, +-inf, +-1e300, the largest double, 1e-300, 100, 101, -1).
// - names: tag < 224: one of the target's vocabulary (the robots' joint names, units, gripper
//   commands, a few wrong ones); else a raw string of up to 64 bytes.
// - counts: the byte modulo (max + 1).
// An exhausted input reads as zeros.
#ifndef CONCHRC_FUZZ_MESSAGE_READER_H_
#define CONCHRC_FUZZ_MESSAGE_READER_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace conchrc::fuzz {

class MessageReader {
 public:
  MessageReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return at_ >= size_; }

  std::uint8_t Byte() { return at_ < size_ ? data_[at_++] : 0; }

  int Count(int max) { return Byte() % (max + 1); }

  double Number() {
    const std::uint8_t tag = Byte();
    if (tag < 96) return static_cast<std::int8_t>(Byte()) / 16.0;
    if (tag < 160) {
      std::uint64_t bits = 0;
      for (int i = 0; i < 8; ++i) bits = (bits << 8) | Byte();
      double value = 0.0;
      std::memcpy(&value, &bits, sizeof value);
      return value;
    }
    constexpr double kInf = std::numeric_limits<double>::infinity();
    static constexpr std::array<double, 11> kSpecial = {
        0.0,    std::numeric_limits<double>::quiet_NaN(), kInf,   -kInf, 1e300,
        -1e300, std::numeric_limits<double>::max(),       1e-300, 100.0, 101.0,
        -1.0};
    return kSpecial[tag % kSpecial.size()];
  }

  std::string Name(const std::vector<std::string>& vocabulary) {
    const std::uint8_t tag = Byte();
    if (tag < 224 && !vocabulary.empty()) return vocabulary[tag % vocabulary.size()];
    const int length = Count(64);
    std::string raw;
    for (int i = 0; i < length; ++i) raw.push_back(static_cast<char>(Byte()));
    return raw;
  }

  std::vector<double> Numbers(int max) {
    std::vector<double> values(static_cast<std::size_t>(Count(max)));
    for (double& value : values) value = Number();
    return values;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace conchrc::fuzz

#endif  // CONCHRC_FUZZ_MESSAGE_READER_H_
