#ifndef FUZZY_VISUAL_SERVO_IO_OUTPUT_PATH_H
#define FUZZY_VISUAL_SERVO_IO_OUTPUT_PATH_H

#include <string>
#include <vector>

namespace fuzzy_visual_servo
{
namespace io
{
/// What may be replaced at an output path.
enum class Replace
{
  RegularFile,  ///< an existing regular file is replaced (atomically), nothing else
  Nothing,      ///< nothing that exists is replaced (bags, unless --force)
};

/// The rule every file the package writes follows: `path` is refused when it is one of `inputs`
/// (compared after resolving links and relative spellings), when something exists there that is
/// not a regular file (a directory, a symbolic link, a FIFO, a device), and, with
/// Replace::Nothing, when anything exists there at all.
/// @param what names the output in the message, e.g. "--bag"
/// @throws std::invalid_argument "<what> <path>: ..." saying which
void requireOutputPath(const std::string& path, const std::vector<std::string>& inputs = {},
                       Replace replace = Replace::RegularFile, const std::string& what = "output");

/// Whether two paths name the same file (after resolving links and relative spellings).
bool samePath(const std::string& a, const std::string& b);

}  // namespace io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_IO_OUTPUT_PATH_H
