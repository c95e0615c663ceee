#include "fuzzy_visual_servo/ros/bag_io.h"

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

#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/io/output_path.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace
{
const std::string kActiveSuffix = ".active";

std::string unindexedMessage(const std::string& path)
{
  return path + ": unindexed bag: the recording did not finish (a killed or crashed rosbag record leaves its bag as " +
         "*.bag.active). Run `rosbag reindex " + path + "` to rebuild the index, then retrain from it";
}

std::string topicList(const rosbag::Bag& bag)
{
  rosbag::View all(bag);
  std::map<std::string, std::string> types;
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    types[c->topic] = c->datatype;
  if (types.empty())
    return "no messages at all";
  std::string list;
  for (const auto& [topic, type] : types)
  {
    rosbag::View one(bag, rosbag::TopicQuery(topic));
    list += (list.empty() ? "" : ", ") + topic + " (" + type + ", " + std::to_string(one.size()) + " messages)";
  }
  return list;
}

/// Every connection of the topic must carry Message with this build's definition; instantiate()
/// would otherwise give null, or the fields of another layout.
template <class Message>
void requireType(rosbag::View& view, const std::string& bag)
{
  const std::string expected = ros::message_traits::DataType<Message>::value();
  const std::string md5 = ros::message_traits::MD5Sum<Message>::value();
  for (const rosbag::ConnectionInfo* c : view.getConnections())
  {
    if (c->datatype != expected)
      throw std::runtime_error(bag + ": topic " + c->topic + ": holds " + c->datatype + " messages, expected " + expected);
    if (c->md5sum != md5)
      throw std::runtime_error(bag + ": topic " + c->topic + ": recorded with another definition of " + expected +
                               " (MD5 " + c->md5sum + ", this build has " + md5 +
                               "); convert the bag with rosbag fix or record it again");
  }
}

/// roscpp sizes an array by the length the bytes claim before it reads the elements, so one
/// damaged length asks for gigabytes, which are allocated and zero-filled before the read runs
/// out of bytes (F-BAG-3). A message is therefore decoded first into the same type with this
/// allocator, which refuses to allocate, in all, more than its budget: a bound that no honest
/// message of that many bytes reaches, since every serialized element takes at least one byte
/// and no element type is 16 times larger in memory than its smallest encoding.
struct AllocationBudget
{
  std::size_t left = 0;
};
thread_local AllocationBudget* budget = nullptr;

/// The budget of this thread's BudgetAllocators while it lives.
class BudgetScope
{
public:
  explicit BudgetScope(std::size_t bytes) : allowed_{ bytes } { budget = &allowed_; }
  ~BudgetScope() { budget = nullptr; }
  BudgetScope(const BudgetScope&) = delete;
  BudgetScope& operator=(const BudgetScope&) = delete;

private:
  AllocationBudget allowed_;
};

struct BudgetExceeded : std::bad_alloc
{
  const char* what() const noexcept override { return "array larger than its message"; }
};

template <class T>
struct BudgetAllocator
{
  using value_type = T;
  template <class U>
  struct rebind  // roscpp and std_msgs still rebind the C++03 way
  {
    using other = BudgetAllocator<U>;
  };
  BudgetAllocator() = default;
  template <class U>
  BudgetAllocator(const BudgetAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t n)
  {
    if (!budget || n > budget->left / sizeof(T))
      throw BudgetExceeded();
    budget->left -= n * sizeof(T);
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept { std::allocator<T>().deallocate(p, n); }
  template <class U>
  bool operator==(const BudgetAllocator<U>&) const noexcept
  {
    return true;
  }
  template <class U>
  bool operator!=(const BudgetAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// The message type with its containers on BudgetAllocator (FeatureTrajectorySample_<...> etc.).
template <class Message>
struct Budgeted;
template <template <class> class Generated, class Allocator>
struct Budgeted<Generated<Allocator>>
{
  using type = Generated<BudgetAllocator<void>>;
};

template <class Message>
[[noreturn]] void failMissing(const rosbag::Bag& bag, const std::string& path, const std::string& topic,
                              const std::string& why)
{
  throw std::runtime_error(path + ": no messages on topic " + topic + " (" +
                           ros::message_traits::DataType<Message>::value() + "), " + why + "; the bag holds " +
                           topicList(bag));
}

/// What one bag holds, read and type-checked: the samples converted, the D_TO_T trials of
/// servo_state (what readRetrainingBags() checks against the samples), the libraries whole.
struct BagContents
{
  std::vector<learning::TrajectorySample> samples;
  std::vector<ReferenceTrajectories::ConstPtr> references;
  std::vector<std::size_t> trials_in_d_to_t;  ///< in the order of the bag; repeats only after another trial
};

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

/// What the framing check learned on the way that reading the messages needs: the largest
/// message record of each connection, in data bytes.
struct BagFraming
{
  std::map<std::uint32_t, std::size_t> largest_message;

  std::size_t largestMessage(std::uint32_t connection) const
  {
    const auto it = largest_message.find(connection);
    return it == largest_message.end() ? 0 : it->second;
  }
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

/// Decodes every message of the topic, in the order of the bag, and hands it to
/// visit(message_instance, message), the message in its Budgeted type: one decode, in place
/// from rosbag's chunk buffer, and nothing kept that visit does not keep. The budget of a
/// message is what an honest message of its connection's largest size could take (the framing
/// check measured them), so a damaged array length is refused before it is allocated.
template <class Message, class Visit>
void forEachMessage(const rosbag::Bag& bag, const std::string& path, const std::string& topic,
                    const BagFraming& framing, Visit visit)
{
  using Decoded = typename Budgeted<Message>::type;
  rosbag::View view(bag, rosbag::TopicQuery(topicNames(topic)));
  requireType<Message>(view, path);
  std::size_t largest = 0;
  for (const rosbag::ConnectionInfo* c : view.getConnections())
    largest = std::max(largest, framing.largestMessage(c->id));
  const std::size_t budget = 16 * largest + (std::size_t(1) << 16);
  for (const rosbag::MessageInstance& m : view)
  {
    const auto where = [&] {
      return path + ": topic " + m.getTopic() + ": message at t = " + std::to_string(m.getTime().toSec()) + " s";
    };
    boost::shared_ptr<Decoded> msg;
    try
    {
      const BudgetScope scope(budget);
      msg = m.instantiate<Decoded>();
    }
    catch (const ros::Exception& e)  // the bytes do not decode as the connection's declared type
    {
      throw std::runtime_error(where() + " does not decode as " + ros::message_traits::DataType<Message>::value() +
                               " (" + e.what() +
                               "): it is damaged, or was written with another type on the same connection");
    }
    catch (const std::bad_alloc&)  // a claimed array length beyond the message's bytes (or memory)
    {
      throw std::runtime_error(where() + " claims an array larger than the message (" + std::to_string(m.size()) +
                               " bytes): the bag is damaged");
    }
    if (!msg)  // requireType() checked the connections; rosbag checks them again
      throw std::runtime_error(where() + " is not a " + ros::message_traits::DataType<Message>::value());
    visit(m, *msg);
  }
}

/// Runs body on the opened bag, turning rosbag's exceptions, which can also come from reading
/// a message of a damaged chunk, into errors naming the bag.
template <class Body>
auto withBag(const std::string& path, Body body)
{
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw std::runtime_error(path + ": no such bag file");
  const BagFraming framing = checkRecordFraming(path);
  try
  {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    return body(bag, framing);
  }
  catch (const rosbag::BagUnindexedException&)
  {
    throw std::runtime_error(unindexedMessage(path));
  }
  catch (const rosbag::BagException& e)
  {
    throw std::runtime_error(path + ": not a readable bag (truncated or corrupt): " + e.what());
  }
}

template <class Message>
std::size_t countTopic(const rosbag::Bag& bag, const std::string& path, const std::string& topic)
{
  rosbag::View view(bag, rosbag::TopicQuery(topicNames(topic)));
  requireType<Message>(view, path);
  return view.size();
}

BagContents readBag(const std::string& path, const BagRequirements& requirements, const BagTopics& topics,
                    bool reference_required_here)
{
  return withBag(path, [&](const rosbag::Bag& bag, const BagFraming& framing) {
    BagContents contents;
    forEachMessage<FeatureTrajectorySample>(bag, path, topics.trajectory_samples, framing,
                                            [&](const rosbag::MessageInstance&, const auto& sample) {
                                              contents.samples.push_back(fromMsg(sample));
                                            });
    // One message per latched connection: after the budgeted decode has shown its lengths honest,
    // it is decoded again into the type the conversions take.
    forEachMessage<ReferenceTrajectories>(bag, path, topics.reference_trajectories, framing,
                                          [&](const rosbag::MessageInstance& m, const auto&) {
                                            contents.references.push_back(m.instantiate<ReferenceTrajectories>());
                                          });
    forEachMessage<ServoState>(bag, path, topics.servo_state, framing,
                               [&](const rosbag::MessageInstance&, const auto& state) {
                                 std::vector<std::size_t>& trials = contents.trials_in_d_to_t;
                                 if (state.phase == ServoState::D_TO_T && (trials.empty() || trials.back() != state.trial))
                                   trials.push_back(state.trial);
                               });
    if (requirements.trajectory_samples && contents.samples.empty())
      failMissing<FeatureTrajectorySample>(bag, path, topics.trajectory_samples,
                                           "so it holds no D->T samples to retrain from open loop (record the "
                                           "controller's trajectory_samples, e.g. with launch/record.launch)");
    if (reference_required_here && contents.references.empty())
      failMissing<ReferenceTrajectories>(bag, path, topics.reference_trajectories,
                                         "so it holds no reference trajectories to retrain in the simulator (record "
                                         "the controller's latched reference_trajectories, e.g. with "
                                         "launch/record.launch)");
    return contents;
  });
}

std::string describeStart(const std::optional<Eigen::Vector3d>& start)
{
  if (!start)
    return "unknown";
  return "(" + std::to_string(start->x()) + ", " + std::to_string(start->y()) + ", " + std::to_string(start->z()) +
         ") m";
}

}  // namespace

std::vector<std::string> topicNames(const std::string& topic)
{
  if (!topic.empty() && topic[0] != '/')
    return { topic, "/" + topic };
  return { topic };
}

void readCheckedBag(const std::string& path, const std::function<void(const rosbag::Bag&)>& body)
{
  withBag(path, [&](const rosbag::Bag& bag, const BagFraming&) {
    body(bag);
    return 0;
  });
}

std::vector<BagInventory> inspectBags(const std::vector<std::string>& paths, const BagTopics& topics)
{
  std::vector<BagInventory> inventories;
  for (const std::string& path : paths)
    inventories.push_back(withBag(path, [&](const rosbag::Bag& bag, const BagFraming&) {
      BagInventory inventory;
      inventory.path = path;
      inventory.trajectory_samples = countTopic<FeatureTrajectorySample>(bag, path, topics.trajectory_samples);
      inventory.reference_trajectories = countTopic<ReferenceTrajectories>(bag, path, topics.reference_trajectories);
      inventory.servo_states = countTopic<ServoState>(bag, path, topics.servo_state);
      return inventory;
    }));
  return inventories;
}

RetrainingInput readRetrainingBags(const std::vector<std::string>& paths, const BagRequirements& requirements,
                                   const BagTopics& topics)
{
  if (paths.empty())
    throw std::runtime_error("no bag given");
  RetrainingInput input;
  for (std::size_t b = 0; b < paths.size(); ++b)
  {
    const std::string& path = paths[b];
    // With several bags, one holding the library is enough (checked after the loop).
    const bool reference_required_here = requirements.reference_trajectories && paths.size() == 1;
    BagContents contents = readBag(path, requirements, topics, reference_required_here);

    const std::string reference_where = path + ", topic " + topics.reference_trajectories;
    std::optional<ReferenceLibrary> library;
    for (std::size_t i = 0; i < contents.references.size(); ++i)
    {
      ReferenceLibrary read = fromMsg(*contents.references[i], reference_where + " message " + std::to_string(i));
      if (!library)
        library = std::move(read);
      else if (read != *library)
        throw std::runtime_error(reference_where + ": message " + std::to_string(i) +
                                 " differs from the first one (the tables were reloaded during the recording); "
                                 "split the bag at the reload with rosbag filter and retrain from each part");
    }
    if (library)
    {
      if (!input.library)
      {
        input.library = std::move(library);
        input.library_bag = path;
      }
      else if (library->library != input.library->library)
        throw std::runtime_error(reference_where + ": another trajectory library than the one in " + input.library_bag +
                                 "; retrain from the bags of one library at a time");
      else
        for (std::size_t i = 0; i < library->starts.size(); ++i)
          if (library->starts[i] != input.library->starts[i])
            throw std::runtime_error(reference_where + ": trajectories[" + std::to_string(i) + "].start: " +
                                     describeStart(library->starts[i]) + ", but " +
                                     describeStart(input.library->starts[i]) + " in " + input.library_bag);
    }

    const std::vector<learning::TrajectorySample> samples = std::move(contents.samples);
    const std::string source = path + ", topic " + topics.trajectory_samples;
    std::vector<learning::RecordedSegment> segments = learning::splitIntoSegments(samples, source);

    // A trial the controller ran in D_TO_T without a recorded sample is a hole in the data.
    std::set<std::size_t> trials_with_samples;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (i == 0 || samples[i].trial != samples[i - 1].trial)
        trials_with_samples.insert(samples[i].trial);
    std::set<std::size_t> reported;
    for (const std::size_t trial : contents.trials_in_d_to_t)
      if (!trials_with_samples.count(trial) && reported.insert(trial).second)
        segments.push_back(learning::RecordedSegment{ source + " (servo_state shows the trial in D_TO_T)", trial, 0, {} });

    input.samples += samples.size();
    for (learning::RecordedSegment& s : segments)
      input.segments.push_back(std::move(s));
  }
  if (requirements.reference_trajectories && !input.library)
  {
    std::string list;
    for (const std::string& p : paths)
      list += (list.empty() ? "" : ", ") + p;
    throw std::runtime_error("no messages on topic " + topics.reference_trajectories +
                             " (fuzzy_visual_servo/ReferenceTrajectories) in any of the bags " + list +
                             ", so there are no reference trajectories to retrain in the simulator");
  }
  return input;
}

namespace
{
/// A rosbag::Bag whose open() or close() threw while writing (a full disk, `ulimit -f`) is still
/// open, and its destructor would close it again and throw out of a noexcept destructor:
/// std::terminate, exit 134 (issue 26). Such a bag is parked here, reachable and never
/// destroyed, until the process ends.
void parkUnclosable(std::unique_ptr<rosbag::Bag> bag)
{
  static std::vector<std::unique_ptr<rosbag::Bag>>* const unclosable = new std::vector<std::unique_ptr<rosbag::Bag>>();
  unclosable->push_back(std::move(bag));
}
}  // namespace

BagWriter::BagWriter(const std::string& path, bool replace) : path_(path), active_path_(path + kActiveSuffix)
{
  try
  {
    io::requireOutputPath(path, {}, replace ? io::Replace::RegularFile : io::Replace::Nothing, "bag");
    // An unfinished recording of somebody's (rosbag record leaves *.bag.active) is no scratch file.
    io::requireOutputPath(active_path_, {}, io::Replace::Nothing, "bag in progress");
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(e.what());
  }
  try
  {
    bag_->open(active_path_, rosbag::bagmode::Write);
  }
  catch (const rosbag::BagException& e)
  {
    parkUnclosable(std::move(bag_));
    std::remove(active_path_.c_str());
    throw std::runtime_error(active_path_ + ": cannot create the bag: " + e.what());
  }
}

BagWriter::~BagWriter()
{
  if (closed_)
    return;
  try
  {
    bag_->close();
  }
  catch (const std::exception&)
  {
    // Nothing to report from a destructor; the partial file goes anyway.
    parkUnclosable(std::move(bag_));
  }
  std::remove(active_path_.c_str());
}

void BagWriter::close()
{
  try
  {
    bag_->close();
  }
  catch (const rosbag::BagException& e)
  {
    throw std::runtime_error(active_path_ + ": cannot finish the bag: " + e.what());
  }
  closed_ = true;
  std::error_code error;
  std::filesystem::rename(active_path_, path_, error);
  if (error)
    throw std::runtime_error(active_path_ + ": cannot rename to " + path_ + ": " + error.message());
}

}  // namespace bag_io
}  // namespace fuzzy_visual_servo
