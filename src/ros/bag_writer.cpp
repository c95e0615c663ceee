// BagWriter: a bag written under <path>.active and renamed into place once closed.
#include "fuzzy_visual_servo/ros/bag_io.h"

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <rosbag/exceptions.h>

#include "fuzzy_visual_servo/io/output_path.h"

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace
{
const std::string kActiveSuffix = ".active";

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
