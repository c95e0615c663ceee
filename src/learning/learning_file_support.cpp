#include "learning_file_support.h"

#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace learning
{
namespace file_support
{
namespace
{
const char* const kIdentifierRule = "must be an identifier ([A-Za-z_][A-Za-z0-9_]*)";
}

std::string readName(const io::YamlField& root)
{
  const io::YamlField field = root.child("name");
  const std::string name = field.asString();
  if (!io::isIdentifier(name))
    field.fail("\"" + name + "\" " + kIdentifierRule);
  return name;
}

void requireIdentifier(const std::string& name, const std::string& what)
{
  if (!io::isIdentifier(name))
    throw std::invalid_argument(what + ": name: \"" + name + "\" " + kIdentifierRule);
}

io::YamlField readCountedSequence(const io::YamlField& root, const char* count_key, const char* list_key)
{
  const io::YamlField count_field = root.child(count_key);
  const int count = count_field.asInt();
  if (count < 1)
    count_field.fail(std::to_string(count) + ", at least 1 is needed");
  const io::YamlField list = root.child(list_key);
  const std::size_t size = list.sequenceSize();
  if (size != static_cast<std::size_t>(count))
    list.fail(std::to_string(size) + " given, but " + count_key + " is " + std::to_string(count) +
              " (a cut or edited file?)");
  return list;
}

void failAt(const io::YamlField& parent, const std::string& separator, const FieldProblem& problem)
{
  throw io::FileFormatError(parent.file(), parent.path() + separator + problem.field, problem.message);
}

}  // namespace file_support
}  // namespace learning
}  // namespace fuzzy_visual_servo
