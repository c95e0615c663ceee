#include "fuzzy_visual_servo/io/output_path.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
namespace fs = std::filesystem;

fs::path canonicalOf(const std::string& path)
{
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  if (error)
    return fs::path(path);
  const fs::path canonical = fs::weakly_canonical(absolute, error);
  return error ? absolute.lexically_normal() : canonical;
}

const char* kindOf(const fs::file_status& s)
{
  switch (s.type())
  {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::symlink:
      return "a symbolic link";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}
}  // namespace

bool samePath(const std::string& a, const std::string& b)
{
  return canonicalOf(a) == canonicalOf(b);
}

void requireOutputPath(const std::string& path, const std::vector<std::string>& inputs, Replace replace,
                       const std::string& what)
{
  const std::string name = what + " " + path;
  if (path.empty())
    throw std::invalid_argument(what + ": empty path");
  for (const std::string& input : inputs)
    if (!input.empty() && samePath(path, input))
      throw std::invalid_argument(name + ": is the input " + input + "; nothing is written over an input");
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path, error);
  if (error || !fs::exists(status))
    return;
  if (!fs::is_regular_file(status))
    throw std::invalid_argument(name + ": exists and is " + kindOf(status) + ", not a regular file; not replaced");
  if (replace == Replace::Nothing)
    throw std::invalid_argument(name + ": exists; give --force to replace it");
}

}  // namespace io
}  // namespace fuzzy_visual_servo
