// A ROS 1 bag file (format 2.0, uncompressed chunks) written from serialized messages, so that
// `conchrc bridge --record-bag` leaves a file ROS's own tools read (rosbag info / play, rqt_bag).
//
// Why our own writer: Debian 12's librosbag-storage-dev cannot be compiled against (rosbag/bag.h
// includes <pluginlib/class_loader.hpp>, and Debian ships only ROS 2's pluginlib 5.2, whose
// headers need rcpputils, which Debian does not package). The format is specified in
// http://wiki.ros.org/Bags/Format/2.0: a version line, a bag header record padded to 4096 bytes,
// chunks of connection and message-data records each followed by one index record per connection
// in it, then every connection record and one chunk-info record per chunk.
//
// Valid C++17 and C++20 (the ROS wall's library, C++17, compiles it). Not thread-safe: the
// caller serialises calls (RosNode holds a mutex).
#ifndef CONCHRC_BRIDGE_BAG_WRITER_H_
#define CONCHRC_BRIDGE_BAG_WRITER_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace conchrc::bridge {

// The bag file cannot be created or written (names the file; exit code 2 through the CLI).
class BagError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A topic's connection: the fields a subscriber's connection header has.
struct BagConnection {
  std::string topic;       // resolved, "/cmd_vel"
  std::string type;        // "geometry_msgs/Twist"
  std::string md5sum;      // the type's MD5, 32 hex digits
  std::string definition;  // the full message definition (gen_msg's concatenated text)
};

// A time in the bag: seconds and nanoseconds (ROS's ros::Time).
struct BagTime {
  std::uint32_t sec = 0, nsec = 0;
};

class BagWriter {
 public:
  // Creates `path`.partial; Close() renames it to `path`, which must not be a directory or a
  // device (a regular file there is replaced). Chunks are closed once they hold `chunk_bytes`.
  // Throws BagError naming the file.
  explicit BagWriter(std::string path, std::size_t chunk_bytes = 768 * 1024);
  // Without Close(): the partial file is removed (nothing half-written is left under `path`).
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // The id of `connection` (registered on first use, by topic and type).
  std::uint32_t Connect(const BagConnection& connection);
  // One message on `connection`, serialized as on the wire without its length prefix. Times
  // that go back (a restarted clock) are recorded at the last time: a bag's index is in time
  // order. Throws BagError on a failed write.
  void Write(std::uint32_t connection, BagTime time, const std::uint8_t* data, std::size_t size);
  // Writes the last chunk and the index, closes the file and renames it. Throws BagError.
  void Close();

  const std::string& path() const { return path_; }
  std::uint64_t messages() const { return messages_; }

 private:
  struct IndexEntry {
    BagTime time;
    std::uint32_t offset;  // into the chunk's data
  };
  struct ChunkInfo {
    std::uint64_t position;
    BagTime start, end;
    std::map<std::uint32_t, std::uint32_t> counts;  // connection -> messages in the chunk
  };

  void FlushChunk();
  void Put(const std::string& bytes);
  void WriteBagHeader(std::uint64_t index_position);

  std::string path_, partial_;
  std::size_t chunk_bytes_;
  std::FILE* file_ = nullptr;
  std::uint64_t position_ = 0;
  std::vector<BagConnection> connections_;
  std::map<std::string, std::uint32_t> connection_ids_;  // topic + '\n' + type -> id
  std::vector<bool> connection_in_file_;                 // its record written into a chunk
  std::string chunk_;                                    // the open chunk's records
  std::map<std::uint32_t, std::vector<IndexEntry>> chunk_index_;
  ChunkInfo chunk_info_;
  std::vector<ChunkInfo> chunks_;
  BagTime last_;
  std::uint64_t messages_ = 0;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_BAG_WRITER_H_
