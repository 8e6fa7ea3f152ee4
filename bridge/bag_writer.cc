#include "bridge/bag_writer.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace conchrc::bridge {
namespace {

// Record opcodes (the "op" header field).
constexpr char kMessageData = 0x02;
constexpr char kBagHeader = 0x03;
constexpr char kIndexData = 0x04;
constexpr char kChunk = 0x05;
constexpr char kChunkInfo = 0x06;
constexpr char kConnection = 0x07;
constexpr std::size_t kBagHeaderLength = 4096;  // the padded bag header record, as rosbag writes
constexpr char kVersionLine[] = "#ROSBAG V2.0\n";

template <typename T>
std::string Bytes(T value) {  // little-endian, as the format and x86 have it
  std::string out(sizeof(T), '\0');
  std::memcpy(out.data(), &value, sizeof(T));
  return out;
}
std::string Bytes(BagTime time) { return Bytes(time.sec) + Bytes(time.nsec); }

// One header field: <length><name>=<value>.
std::string Field(const std::string& name, const std::string& value) {
  return Bytes(static_cast<std::uint32_t>(name.size() + 1 + value.size())) + name + "=" + value;
}

// A record: <header length><header><data length><data>.
std::string Record(const std::string& header, const std::string& data) {
  return Bytes(static_cast<std::uint32_t>(header.size())) + header +
         Bytes(static_cast<std::uint32_t>(data.size())) + data;
}

bool Before(BagTime a, BagTime b) { return a.sec < b.sec || (a.sec == b.sec && a.nsec < b.nsec); }

std::string ConnectionRecord(std::uint32_t id, const BagConnection& c) {
  const std::string header =
      Field("op", std::string(1, kConnection)) + Field("conn", Bytes(id)) + Field("topic", c.topic);
  const std::string data = Field("topic", c.topic) + Field("type", c.type) +
                           Field("md5sum", c.md5sum) + Field("message_definition", c.definition);
  return Record(header, data);
}

}  // namespace

BagWriter::BagWriter(std::string path, std::size_t chunk_bytes)
    : path_(std::move(path)), partial_(path_ + ".partial"), chunk_bytes_(chunk_bytes) {
  struct stat existing {};
  if (::stat(path_.c_str(), &existing) == 0 && !S_ISREG(existing.st_mode)) {
    throw BagError(path_ + ": cannot record a bag there (not a regular file)");
  }
  file_ = std::fopen(partial_.c_str(), "wb");
  if (file_ == nullptr) {
    throw BagError(partial_ + ": cannot create the bag file (" + std::strerror(errno) + ")");
  }
  Put(kVersionLine);
  WriteBagHeader(0);  // rewritten with the index's position at Close
}

BagWriter::~BagWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(partial_.c_str());
  }
}

void BagWriter::Put(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw BagError(partial_ + ": cannot write the bag file (" + std::strerror(errno) + ")");
  }
  position_ += bytes.size();
}

void BagWriter::WriteBagHeader(std::uint64_t index_position) {
  const std::string header =
      Field("op", std::string(1, kBagHeader)) + Field("index_pos", Bytes(index_position)) +
      Field("conn_count", Bytes(static_cast<std::uint32_t>(connections_.size()))) +
      Field("chunk_count", Bytes(static_cast<std::uint32_t>(chunks_.size())));
  // padded with spaces to the record length rosbag uses, so the header can be rewritten in place
  const std::size_t padding = kBagHeaderLength - header.size() - 8;
  Put(Record(header, std::string(padding, ' ')));
}

std::uint32_t BagWriter::Connect(const BagConnection& connection) {
  const std::string key = connection.topic + '\n' + connection.type;
  const auto found = connection_ids_.find(key);
  if (found != connection_ids_.end()) return found->second;
  const auto id = static_cast<std::uint32_t>(connections_.size());
  connections_.push_back(connection);
  connection_in_file_.push_back(false);
  connection_ids_.emplace(key, id);
  return id;
}

void BagWriter::Write(std::uint32_t connection, BagTime time, const std::uint8_t* data,
                      std::size_t size) {
  if (file_ == nullptr) throw BagError(path_ + ": the bag is closed");
  if (Before(time, last_)) time = last_;
  last_ = time;
  if (!connection_in_file_.at(connection)) {
    // the connection's record goes into the chunk before its first message (as rosbag writes)
    chunk_ += ConnectionRecord(connection, connections_[connection]);
    connection_in_file_[connection] = true;
  }
  if (chunk_info_.counts.empty()) chunk_info_.start = time;
  chunk_info_.end = time;
  ++chunk_info_.counts[connection];
  chunk_index_[connection].push_back({time, static_cast<std::uint32_t>(chunk_.size())});
  const std::string header = Field("op", std::string(1, kMessageData)) +
                             Field("conn", Bytes(connection)) + Field("time", Bytes(time));
  chunk_ += Record(header, std::string(reinterpret_cast<const char*>(data), size));
  ++messages_;
  if (chunk_.size() >= chunk_bytes_) FlushChunk();
}

void BagWriter::FlushChunk() {
  if (chunk_info_.counts.empty()) return;
  chunk_info_.position = position_;
  const std::string header = Field("op", std::string(1, kChunk)) + Field("compression", "none") +
                             Field("size", Bytes(static_cast<std::uint32_t>(chunk_.size())));
  Put(Record(header, chunk_));
  for (const auto& [connection, entries] : chunk_index_) {
    std::string data;
    for (const IndexEntry& entry : entries) data += Bytes(entry.time) + Bytes(entry.offset);
    const std::string index_header =
        Field("op", std::string(1, kIndexData)) + Field("ver", Bytes(std::uint32_t{1})) +
        Field("conn", Bytes(connection)) +
        Field("count", Bytes(static_cast<std::uint32_t>(entries.size())));
    Put(Record(index_header, data));
  }
  chunks_.push_back(std::move(chunk_info_));
  chunk_info_ = {};
  chunk_.clear();
  chunk_index_.clear();
}

void BagWriter::Close() {
  if (file_ == nullptr) return;
  FlushChunk();
  const std::uint64_t index_position = position_;
  for (std::uint32_t id = 0; id < connections_.size(); ++id) {
    Put(ConnectionRecord(id, connections_[id]));
  }
  for (const ChunkInfo& chunk : chunks_) {
    std::string data;
    for (const auto& [connection, count] : chunk.counts) data += Bytes(connection) + Bytes(count);
    const std::string header =
        Field("op", std::string(1, kChunkInfo)) + Field("ver", Bytes(std::uint32_t{1})) +
        Field("chunk_pos", Bytes(chunk.position)) + Field("start_time", Bytes(chunk.start)) +
        Field("end_time", Bytes(chunk.end)) +
        Field("count", Bytes(static_cast<std::uint32_t>(chunk.counts.size())));
    Put(Record(header, data));
  }
  if (std::fseek(file_, static_cast<long>(sizeof(kVersionLine) - 1), SEEK_SET) != 0) {
    throw BagError(partial_ + ": cannot write the bag file's header");
  }
  const std::uint64_t end = position_;
  WriteBagHeader(index_position);
  position_ = end;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed || std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(partial_.c_str());
    throw BagError(path_ + ": cannot finish the bag file (" + reason + ")");
  }
}

}  // namespace conchrc::bridge
