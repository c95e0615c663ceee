#include "bag_framing.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include <bzlib.h>
#include <ros/exception.h>
#include <roslz4/lz4s.h>
#include <rosbag/exceptions.h>
#include <rosbag/query.h>
#include <rosbag/view.h>

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace detail
{
namespace
{
/// A bag file mapped read-only into memory, for the framing check: the walk reads it in place,
/// without a copy of the file (a 90 MB bag took 0.6 s to copy into a string through
/// istreambuf_iterator, longer than rosbag takes to open it).
class MappedFile
{
public:
  explicit MappedFile(const std::string& path)
  {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      throw std::runtime_error(path + ": cannot open the bag: " + std::strerror(errno));
    struct stat st;
    if (::fstat(fd, &st) != 0)
    {
      const int error = errno;
      ::close(fd);
      throw std::runtime_error(path + ": cannot read the bag: " + std::strerror(error));
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0)
    {
      void* data = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (data == MAP_FAILED)
      {
        const int error = errno;
        ::close(fd);
        throw std::runtime_error(path + ": cannot read the bag: " + std::strerror(error));
      }
      data_ = static_cast<const char*>(data);
      ::madvise(data, size_, MADV_SEQUENTIAL);
    }
    ::close(fd);
  }
  ~MappedFile()
  {
    if (data_)
      ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return { data_, size_ }; }

private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// rosbag trusts the lengths a bag's records give: a header length of 4 GiB is allocated before
/// the read fails, a header field may claim bytes beyond its header, which rosbag then copies
/// from the heap, and a message index may point anywhere into its chunk, where rosbag parses
/// a header without checking it fits (fuzz_bag, docs/sanitizers_and_fuzzing.md). So the framing
/// is checked first: each record <header length><header><data length><data>, at the top level and
/// inside every chunk (bz2 and lz4 chunks decompressed), must keep its fields within its header
/// (and a connection record's within the connection header that is its data) and its lengths
/// plausible, and every offset an index-data record gives must be the start of a
/// message record of the chunk before it. A record cut off at the end of the file (a recorder that
/// crashed) is left to rosbag, which says how to reindex.
///
/// The walk reads the file in place and allocates nothing per record (header fields are views
/// into the bytes, the records' offsets a sorted vector), so that it costs a small part of what
/// rosbag itself takes to open and read the bag (bench_retrain).
class RecordFraming
{
public:
  explicit RecordFraming(const std::string& path) : path_(path) {}

  /// Walks the top-level records from begin, and checks that the positions rosbag jumps to (the
  /// bag header's index_pos, each chunk info's chunk_pos) are records of the walk.
  BagFraming check(std::string_view bytes, std::size_t begin) const
  {
    Walk top;
    BagFraming framing;
    walk(bytes, begin, "top-level", &top, &framing);
    for (const auto& [record, position, is_index] : top.jumps)
    {
      if (position == 0 && is_index)
        continue;  // a bag header without index: rosbag says how to reindex (a chunk at 0 is none)
      // rosbag reads the index from there on, into the tail that was not checked.
      if (!top.complete)
        fail("top-level", record,
             "an index (at byte " + std::to_string(position) + "), but the file ends inside a record");
      if (position >= bytes.size())
        fail("top-level", record, "a position (" + std::to_string(position) + ") beyond the end of the file");
      if (find(top.ops, position) == top.ops.end())
        fail("top-level", record, "a position (" + std::to_string(position) + ") that is not the start of a record");
    }
    return framing;
  }

private:
  static constexpr std::size_t kMaxHeader = std::size_t(1) << 20;  // rosbag's headers are a few kB
  static constexpr std::size_t kMaxData = std::size_t(1) << 30;
  static constexpr char kOpMessage = '\x02', kOpIndex = '\x04', kOpChunk = '\x05', kOpChunkInfo = '\x06',
                        kOpConnection = '\x07';

  /// Each whole record's start and op, in the order of the walk, which is that of the offsets.
  using Ops = std::vector<std::pair<std::size_t, char>>;

  struct Walk
  {
    Ops ops;
    std::vector<std::tuple<std::size_t, std::size_t, bool>> jumps;  ///< (record, position it names, index_pos)
    bool complete = true;                                           ///< no cut-off tail
  };

  /// A record header's fields as (name, value) views into the bytes. rosbag parses them into a
  /// map, so of two fields of one name the last one counts, as value() returns it.
  class Fields
  {
  public:
    std::optional<std::string_view> value(std::string_view name) const
    {
      std::optional<std::string_view> found;
      for (const auto& [n, v] : fields_)
        if (n == name)
          found = v;
      return found;
    }
    void clear() { fields_.clear(); }
    void add(std::string_view name, std::string_view value) { fields_.emplace_back(name, value); }

  private:
    std::vector<std::pair<std::string_view, std::string_view>> fields_;
  };

  static Ops::const_iterator find(const Ops& ops, std::size_t offset)
  {
    const auto it = std::lower_bound(ops.begin(), ops.end(), offset,
                                     [](const std::pair<std::size_t, char>& op, std::size_t o) { return op.first < o; });
    return it != ops.end() && it->first == offset ? it : ops.end();
  }

  /// Walks the records of bytes from begin into out; chunks are walked in turn, and each
  /// index-data record checked against the chunk before it. Message records of a chunk count
  /// into framing's largest message of their connection.
  void walk(std::string_view bytes, std::size_t begin, const char* where, Walk* out, BagFraming* framing) const
  {
    std::size_t at = begin;
    std::size_t chunk_at = 0;
    Walk chunk;  // the records of the last chunk
    bool chunk_seen = false;
    Fields fields;
    std::string decompressed;
    while (at < bytes.size())
    {
      if (bytes.size() - at < 4)
        return void(out->complete = false);  // a cut-off tail
      const std::size_t header_length = word(bytes, at);
      if (header_length > kMaxHeader)
        fail(where, at, "a record header of " + std::to_string(header_length) + " bytes");
      if (bytes.size() - at - 4 < header_length)
        return void(out->complete = false);  // rosbag's read of the header fails before it parses it
      // rosbag parses a whole header even when the file ends right after it.
      headerFields(bytes.substr(at + 4, header_length), where, at, "header", &fields);
      // rosbag jumps to these whatever the record's data, even one that runs past the file.
      for (const char* name : { "index_pos", "chunk_pos" })
        if (fields.value(name))
          out->jumps.emplace_back(at, field(fields, name, 8, where, at), std::string_view(name) == "index_pos");
      if (bytes.size() - at - 4 - header_length < 4)
        return void(out->complete = false);
      const std::size_t data_at = at + 4 + header_length + 4;
      const std::size_t data_length = word(bytes, data_at - 4);
      if (data_length > kMaxData)
        fail(where, at, "a record of " + std::to_string(data_length) + " data bytes");
      if (bytes.size() - data_at < data_length)
        return void(out->complete = false);
      const std::optional<std::string_view> op = fields.value("op");
      const char code = !op || op->size() != 1 ? '\0' : (*op)[0];
      out->ops.emplace_back(at, code);  // a whole record, fields within its header: rosbag may jump here
      const std::string_view data = bytes.substr(data_at, data_length);
      if (code == kOpChunk)
      {
        chunk.ops.clear();
        chunk.jumps.clear();
        chunk.complete = true;
        walk(chunkBytes(data, fields, at, &decompressed), 0, "chunk", &chunk, framing);
        if (!chunk.complete)
          fail(where, at, "a chunk whose last record runs past the chunk");
        chunk_at = at;
        chunk_seen = true;
      }
      else if (code == kOpMessage)
      {
        const std::optional<std::string_view> connection = fields.value("conn");
        if (connection && connection->size() == 4)  // else rosbag refuses the record itself
        {
          std::size_t& largest = framing->largest_message[std::uint32_t(word(*connection, 0))];
          largest = std::max(largest, data_length);
        }
      }
      else if (code == kOpConnection)  // its data is the connection's header, which rosbag parses as trusted
      {
        Fields connection_header;
        headerFields(data, where, at, "connection header", &connection_header);
      }
      else if (code == kOpChunkInfo)
        checkChunkInfo(fields, data_length, where, at);
      else if (code == kOpIndex)
      {
        if (!chunk_seen)
          fail(where, at, "an index-data record before any chunk");
        checkIndex(fields, data, chunk.ops, chunk_at, where, at);
      }
      at = data_at + data_length;
    }
  }

  /// A chunk's records as rosbag will see them: uncompressed, or decompressed (into *buffer) to
  /// the size the chunk gives (rosbag reads into a buffer of that size whatever the decompressor
  /// produced).
  std::string_view chunkBytes(std::string_view data, const Fields& fields, std::size_t at, std::string* buffer) const
  {
    const std::optional<std::string_view> compression = fields.value("compression");
    if (!compression)
      fail("top-level", at, "a chunk without a compression field");
    if (*compression == "none")
      return data;
    const std::size_t size = field(fields, "size", 4, "top-level", at);
    if (size > kMaxData)
      fail("top-level", at, "a chunk of " + std::to_string(size) + " uncompressed bytes");
    buffer->assign(size, '\0');
    unsigned int produced = static_cast<unsigned int>(size);
    std::string in(data);  // both decompressors take a non-const input
    bool ok = false;
    if (*compression == "bz2")
      ok = BZ2_bzBuffToBuffDecompress(buffer->data(), &produced, in.data(), static_cast<unsigned int>(in.size()), 0,
                                      0) == BZ_OK;
    else if (*compression == "lz4")
      ok = roslz4_buffToBuffDecompress(in.data(), static_cast<unsigned int>(in.size()), buffer->data(), &produced) ==
           ROSLZ4_OK;
    else
      fail("top-level", at, "a chunk compressed as \"" + std::string(*compression) + "\" (rosbag knows none, bz2, lz4)");
    if (!ok || produced != size)
      fail("top-level", at,
           "a " + std::string(*compression) + " chunk that does not decompress to the " + std::to_string(size) +
               " bytes it gives");
    return *buffer;
  }

  /// A chunk-info record (version 1): `count` entries of (connection, message count), 8 bytes
  /// each. rosbag reads as many as `count` says and the next record from where that leaves it.
  void checkChunkInfo(const Fields& fields, std::size_t data_length, const char* where, std::size_t at) const
  {
    if (field(fields, "ver", 4, where, at) != 1)
      fail(where, at, "a chunk-info record of a version other than 1");
    const std::size_t count = field(fields, "count", 4, where, at);
    if (data_length / 8 != count || data_length % 8 != 0)
      fail(where, at,
           "a chunk-info record of " + std::to_string(count) + " connections in " + std::to_string(data_length) +
               " bytes (8 per connection)");
  }

  /// An index-data record (version 1): count entries of (time, offset) for one connection, each
  /// offset that of a message record in the chunk before (connection records may precede it).
  void checkIndex(const Fields& fields, std::string_view data, const Ops& chunk_ops, std::size_t chunk_at,
                  const char* where, std::size_t at) const
  {
    if (field(fields, "ver", 4, where, at) != 1)
      fail(where, at, "an index-data record of a version other than 1");
    field(fields, "conn", 4, where, at);
    const std::size_t count = field(fields, "count", 4, where, at);
    if (data.size() / 12 != count || data.size() % 12 != 0)
      fail(where, at,
           "an index-data record of " + std::to_string(count) + " entries in " + std::to_string(data.size()) +
               " bytes (12 per entry)");
    for (std::size_t e = 0; e < count; ++e)
    {
      const std::size_t offset = word(data, e * 12 + 8);
      auto record = find(chunk_ops, offset);
      const bool starts_a_record = record != chunk_ops.end();
      while (record != chunk_ops.end() && record->second == kOpConnection)
        ++record;
      if (!starts_a_record || record == chunk_ops.end() || record->second != kOpMessage)
        fail(where, at,
             "an index entry (" + std::to_string(e) + ") at offset " + std::to_string(offset) +
                 " that is not a message record of the chunk at byte " + std::to_string(chunk_at));
    }
  }

  /// A little-endian unsigned field of the given width; refused when it has another.
  std::size_t field(const Fields& fields, const char* name, std::size_t width, const char* where,
                    std::size_t at) const
  {
    const std::optional<std::string_view> value = fields.value(name);
    if (!value || value->size() != width)
      fail(where, at, std::string("a field ") + name + " that is not " + std::to_string(width) + " bytes");
    std::size_t v = 0;
    for (std::size_t i = width; i-- > 0;)
      v = (v << 8) | static_cast<unsigned char>((*value)[i]);
    return v;
  }

  static std::size_t word(std::string_view bytes, std::size_t at)
  {
    std::size_t v = 0;
    for (int i = 3; i >= 0; --i)
      v = (v << 8) | static_cast<unsigned char>(bytes[at + std::size_t(i)]);
    return v;
  }

  /// Splits a header into *fields; each must lie within the header and hold a '='.
  void headerFields(std::string_view header, const char* where, std::size_t at, const char* what,
                    Fields* fields) const
  {
    fields->clear();
    for (std::size_t f = 0; f < header.size();)
    {
      if (header.size() - f < 4 || word(header, f) > header.size() - f - 4)
        fail(where, at, std::string("a ") + what + " field that runs past its " + what);
      const std::string_view field = header.substr(f + 4, word(header, f));
      const std::size_t eq = field.find('=');
      if (eq == std::string_view::npos)
        fail(where, at, std::string("a ") + what + " field without '='");
      fields->add(field.substr(0, eq), field.substr(eq + 1));
      f += 4 + field.size();
    }
  }

  [[noreturn]] void fail(const char* where, std::size_t at, const std::string& what) const
  {
    throw std::runtime_error(path_ + ": not a readable bag (truncated or corrupt): " + what + " in the " + where +
                             " record at byte " + std::to_string(at));
  }

  std::string path_;
};
}  // namespace

BagFraming checkRecordFraming(const std::string& path)
{
  const MappedFile file(path);
  const std::string_view bytes = file.bytes();
  // rosbag scans the first line as "#ROS%s V%d.%d", so any word after "#ROS" passes it: only
  // the line rosbag writes is accepted here.
  if (bytes.substr(0, 4) != "#ROS")
    return {};  // rosbag says what it is not
  static constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
  if (bytes.substr(0, kMagic.size()) != kMagic)
    throw std::runtime_error(path + ": not a readable bag (truncated or corrupt): its first line is not \"#ROSBAG V2.0\"");
  return RecordFraming(path).check(bytes, kMagic.size());
}
}  // namespace detail
}  // namespace bag_io
}  // namespace fuzzy_visual_servo
