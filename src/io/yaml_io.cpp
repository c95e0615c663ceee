#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/io/output_path.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <utility>

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
const char* const kRootPath = "(document)";

std::vector<std::string> splitLines(const std::string& text)
{
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

bool isPlainKey(const std::string& key)
{
  if (key.empty())
    return false;
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      return false;
  return key.front() != '-';
}

// A syntax error leaves no node tree to name the field by, so it is recovered from the text:
// walking up from the error line, each line with a "key:" indented less than the previous one
// found is an enclosing block-style field. Empty when no such key precedes the error.
std::string enclosingFieldPath(const std::vector<std::string>& lines, std::size_t error_line)
{
  std::vector<std::string> keys;
  std::size_t indent_limit = std::string::npos;
  for (std::size_t i = std::min(error_line + 1, lines.size()); i-- > 0;)
  {
    const std::string& line = lines[i];
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line[start] == '#' || start >= indent_limit)
      continue;
    const std::size_t colon = line.find(':', start);
    if (colon == std::string::npos || !isPlainKey(line.substr(start, colon - start)))
      continue;
    keys.push_back(line.substr(start, colon - start));
    indent_limit = start;
    if (start == 0)
      break;
  }
  std::string path;
  for (auto key = keys.rbegin(); key != keys.rend(); ++key)
    path += (path.empty() ? "" : ".") + *key;
  return path;
}

// Line on which the outermost flow collection ([...] or {...}) still open at error_line began,
// or error_line itself. A parser reports an unclosed flow collection where it gives up, often
// several lines later in another field; the field is the one where the bracket opened.
std::size_t flowStartLine(const std::vector<std::string>& lines, std::size_t error_line)
{
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < lines.size() && i <= error_line; ++i)
  {
    char quote = 0;
    for (std::size_t j = 0; j < lines[i].size(); ++j)
    {
      const char c = lines[i][j];
      if (quote != 0)
        quote = c == quote ? 0 : quote;
      else if (c == '\'' || c == '"')
        quote = c;
      else if (c == '#' && (j == 0 || lines[i][j - 1] == ' '))
        break;
      else if (c == '[' || c == '{')
        open.push_back(i);
      else if ((c == ']' || c == '}') && !open.empty())
        open.pop_back();
    }
  }
  return open.empty() ? error_line : open.front();
}

FileFormatError syntaxError(const std::string& text, const std::string& source, const YAML::ParserException& e)
{
  if (e.mark.is_null())
    return FileFormatError(source, kRootPath, "not valid YAML (" + e.msg + ")");
  // yaml-cpp counts lines and columns from 0.
  const std::vector<std::string> lines = splitLines(text);
  const std::size_t error_line = static_cast<std::size_t>(e.mark.line);
  const std::size_t line = flowStartLine(lines, error_line);
  const std::string position =
      "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
  const std::string path = enclosingFieldPath(lines, line);
  std::string shown = " at end of file";
  if (line < lines.size() && lines[line].find_first_not_of(' ') != std::string::npos)
  {
    constexpr std::size_t kMaxShown = 60;
    shown = lines[line].size() > kMaxShown ? lines[line].substr(0, kMaxShown) + "..." : lines[line];
    shown = " near \"" + shown + "\"";
  }
  return FileFormatError(source, path.empty() ? position : path + " (" + position + ")",
                         "not valid YAML (" + e.msg + ")" + shown);
}

std::string systemError(const std::string& path, const std::string& step)
{
  return path + ": " + step + ": " + std::strerror(errno);
}

bool writeAll(int fd, const std::string& contents)
{
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0)
  {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0)
    {
      if (errno == EINTR)
        continue;
      return false;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return true;
}

// Removes the temporary file unless it has been renamed into place.
class TemporaryFile
{
public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)) {}
  ~TemporaryFile()
  {
    if (!committed_)
      ::unlink(path_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  void commit() { committed_ = true; }

private:
  std::string path_;
  bool committed_ = false;
};

}  // namespace

FileFormatError::FileFormatError(const std::string& file, const std::string& field, const std::string& message)
  : std::runtime_error(file + ": " + field + ": " + message), file_(file), field_(field)
{
}

YamlField::YamlField(std::string file, std::string path, YAML::Node node)
  : file_(std::move(file)), path_(std::move(path)), node_(std::move(node))
{
}

YamlField YamlField::loadFile(const std::string& path)
{
  return parse(readTextFile(path), path);
}

YamlField YamlField::parse(const std::string& text, const std::string& source)
{
  YAML::Node root;
  try
  {
    root = YAML::Load(text);
  }
  catch (const YAML::ParserException& e)
  {
    throw syntaxError(text, source, e);
  }
  YamlField field(source, kRootPath, root);
  if (!root.IsMap())
    field.fail("empty, or not a YAML mapping");
  return field;
}

std::string YamlField::memberPath(const std::string& key) const
{
  return path_ == kRootPath ? key : path_ + "." + key;
}

bool YamlField::has(const std::string& key) const
{
  return node_.IsMap() && node_[key].IsDefined();
}

YamlField YamlField::child(const std::string& key) const
{
  if (!node_.IsMap())
    fail("not a mapping, so field " + key + " cannot be read");
  const YAML::Node member = node_[key];
  if (!member.IsDefined())
    throw FileFormatError(file_, memberPath(key), "missing field");
  return YamlField(file_, memberPath(key), member);
}

YamlField YamlField::element(std::size_t i) const
{
  const std::size_t size = sequenceSize();
  if (i >= size)
    fail("element " + std::to_string(i) + " requested of " + std::to_string(size));
  return YamlField(file_, path_ + "[" + std::to_string(i) + "]", node_[i]);
}

std::size_t YamlField::sequenceSize() const
{
  if (!node_.IsSequence())
    fail("not a sequence");
  return node_.size();
}

void YamlField::allowOnlyKeys(std::initializer_list<const char*> allowed) const
{
  if (!node_.IsMap())
    fail("not a mapping");
  std::set<std::string> seen;
  for (const auto& member : node_)
  {
    if (!member.first.IsScalar())
      fail("has a key that is not a scalar");
    const std::string key = member.first.Scalar();
    bool known = false;
    for (const char* name : allowed)
      known = known || key == name;
    if (!known)
      throw FileFormatError(file_, memberPath(key), "unknown field");
    if (!seen.insert(key).second)
      throw FileFormatError(file_, memberPath(key), "field given twice");
  }
}

double YamlField::asDouble() const
{
  double value = 0.0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, value))
    fail("not a number");
  if (!std::isfinite(value))
    fail("not a finite number");
  return value;
}

int YamlField::asInt() const
{
  int value = 0;
  if (!node_.IsScalar() || !YAML::convert<int>::decode(node_, value))
    fail("not an integer");
  return value;
}

namespace
{
/// Offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or npos. The writer would replace it,
/// so a file read and written back would change.
std::size_t invalidUtf8At(const std::string& text)
{
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();)
  {
    const unsigned char c = byte(i);
    std::size_t length = 0;
    unsigned lowest = 0x80, highest = 0xBF;  // range of the second byte
    if (c < 0x80)
      length = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      length = 2;
    else if (c >= 0xE0 && c <= 0xEF)
    {
      length = 3;
      lowest = c == 0xE0 ? 0xA0 : 0x80;
      highest = c == 0xED ? 0x9F : 0xBF;
    }
    else if (c >= 0xF0 && c <= 0xF4)
    {
      length = 4;
      lowest = c == 0xF0 ? 0x90 : 0x80;
      highest = c == 0xF4 ? 0x8F : 0xBF;
    }
    else
      return i;
    if (i + length > text.size())
      return i;
    for (std::size_t k = 1; k < length; ++k)
    {
      const unsigned b = byte(i + k);
      if (k == 1 ? (b < lowest || b > highest) : (b < 0x80 || b > 0xBF))
        return i;
    }
    i += length;
  }
  return std::string::npos;
}
}  // namespace

std::string YamlField::asString() const
{
  if (!node_.IsScalar())
    fail("not a scalar");
  const std::size_t bad = invalidUtf8At(node_.Scalar());
  if (bad != std::string::npos)
    fail("not valid UTF-8 (byte " + std::to_string(bad) + ")");
  return node_.Scalar();
}

std::vector<double> YamlField::asDoubles() const
{
  const std::size_t size = sequenceSize();
  std::vector<double> values;
  values.reserve(size);
  for (std::size_t i = 0; i < size; ++i)
    values.push_back(element(i).asDouble());
  return values;
}

std::map<std::string, std::string> YamlField::asScalarMap() const
{
  if (!node_.IsMap())
    fail("not a mapping");
  std::map<std::string, std::string> values;
  for (const auto& member : node_)
  {
    if (!member.first.IsScalar())
      fail("has a key that is not a scalar");
    const std::string key = member.first.Scalar();
    if (invalidUtf8At(key) != std::string::npos)
      fail("has a key that is not valid UTF-8");
    const YamlField value(file_, memberPath(key), member.second);
    if (!values.emplace(key, value.asString()).second)
      value.fail("field given twice");
  }
  return values;
}

void YamlField::fail(const std::string& message) const
{
  throw FileFormatError(file_, path_, message);
}

bool isIdentifier(const std::string& name)
{
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())))
    return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  return true;
}

int checkSchemaVersion(const YamlField& root, int supported)
{
  const YamlField field = root.child("schema_version");
  const int version = field.asInt();
  if (version != supported)
    field.fail("unsupported version " + std::to_string(version) + ", this build reads version " +
               std::to_string(supported));
  return version;
}

std::string formatDouble(double value)
{
  if (!std::isfinite(value))
    throw std::invalid_argument("formatDouble: value is not finite");
  char buffer[64];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, result.ptr);
  if (text.find('.') == std::string::npos)
  {
    const std::size_t exponent = text.find('e');
    text.insert(exponent == std::string::npos ? text.size() : exponent, ".0");
  }
  return text;
}

void emitText(YAML::Emitter& out, const std::string& text)
{
  const bool control = std::any_of(text.begin(), text.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7F;
  });
  if (control)
    out << YAML::DoubleQuoted;
  out << text;
}

void emitDouble(YAML::Emitter& out, double value)
{
  out << formatDouble(value);
}

void emitDoubles(YAML::Emitter& out, const std::vector<double>& values)
{
  out << YAML::Flow << YAML::BeginSeq;
  for (double value : values)
    emitDouble(out, value);
  out << YAML::EndSeq;
}

std::string emittedText(const YAML::Emitter& out)
{
  if (!out.good())
    throw std::runtime_error("YAML emitter: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

std::string readTextFile(const std::string& path, std::size_t max_bytes)
{
  // Opened without blocking (a FIFO with no writer would block open() and read() for ever, and
  // with them the nodelet's callback, issue 26), then checked on the descriptor itself, so the
  // file checked is the file read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw std::runtime_error(systemError(path, "cannot open for reading"));
  struct Closer
  {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{ fd };
  struct stat st;
  if (::fstat(fd, &st) != 0)
    throw std::runtime_error(systemError(path, "cannot stat"));
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": not a regular file (" +
                             (S_ISDIR(st.st_mode)  ? "a directory" :
                              S_ISFIFO(st.st_mode) ? "a FIFO" :
                              S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" :
                              S_ISSOCK(st.st_mode) ? "a socket" : "not a file") +
                             "), refused");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw std::runtime_error(path + ": " + std::to_string(st.st_size) + " bytes, more than the " +
                             std::to_string(max_bytes) + " bytes a table or configuration file may have; refused");
  std::string contents;
  char buffer[65536];
  for (;;)
  {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0)
      throw std::runtime_error(systemError(path, "cannot read"));
    if (n == 0)
      break;
    contents.append(buffer, static_cast<std::size_t>(n));
    if (contents.size() > max_bytes)  // grew while being read
      throw std::runtime_error(path + ": more than the " + std::to_string(max_bytes) +
                               " bytes a table or configuration file may have; refused");
  }
  return contents;
}

namespace
{
/// One file of an atomic write: its contents in a flushed temporary file beside it, renamed over
/// it by commit(); removed unless committed.
class StagedFile
{
public:
  StagedFile(const std::string& path, const std::string& contents) : path_(path)
  {
    try
    {
      requireOutputPath(path);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::runtime_error(e.what());
    }
    const std::filesystem::path target(path);
    directory_ = target.has_parent_path() ? target.parent_path().string() : std::string(".");
    std::string temporary = (target.parent_path() / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
    const int fd = ::mkstemp(temporary.data());
    if (fd < 0)
      throw std::runtime_error(systemError(path, "cannot create a temporary file in " + directory_));
    guard_ = std::make_unique<TemporaryFile>(temporary);
    temporary_ = temporary;
    struct stat existing;
    const mode_t mode = ::stat(path.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : 0644;
    const bool written = ::fchmod(fd, mode) == 0 && writeAll(fd, contents) && ::fsync(fd) == 0;
    const int write_errno = errno;
    if (::close(fd) != 0 && written)
      throw std::runtime_error(systemError(path, "cannot close temporary file " + temporary));
    if (!written)
    {
      errno = write_errno;
      throw std::runtime_error(systemError(path, "cannot write temporary file " + temporary));
    }
  }

  void commit()
  {
    if (::rename(temporary_.c_str(), path_.c_str()) != 0)
      throw std::runtime_error(systemError(path_, "cannot rename " + temporary_ + " over it"));
    guard_->commit();
    // Makes the rename itself durable. The new file is already in place, so a failure here is
    // not reported: the caller could do nothing about it and the content is correct.
    const int dir_fd = ::open(directory_.c_str(), O_RDONLY | O_DIRECTORY);
    if (dir_fd >= 0)
    {
      ::fsync(dir_fd);
      ::close(dir_fd);
    }
  }

private:
  std::string path_, directory_, temporary_;
  std::unique_ptr<TemporaryFile> guard_;
};
}  // namespace

void writeFileAtomically(const std::string& path, const std::string& contents)
{
  StagedFile(path, contents).commit();
}

void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files)
{
  // Every file written and flushed before any is replaced: a full disk or a refused path leaves
  // them all as they were.
  std::vector<std::unique_ptr<StagedFile>> staged;
  for (const auto& [path, contents] : files)
    staged.push_back(std::make_unique<StagedFile>(path, contents));
  for (auto& file : staged)
    file->commit();
}

}  // namespace io
}  // namespace fuzzy_visual_servo
