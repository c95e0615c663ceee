#ifndef FUZZY_VISUAL_SERVO_ROS_RELOAD_SERVICE_H
#define FUZZY_VISUAL_SERVO_ROS_RELOAD_SERVICE_H

// A std_srvs/Trigger service served off the data path: on a callback queue and thread of its
// own, so that a slow table file (a large one, a slow disk) delays the reply, never an image.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/spinner.h>
#include <std_srvs/Trigger.h>

namespace fuzzy_visual_servo
{
/// A reply fit for a service response and the log: control characters and bytes that are not
/// printable ASCII (a table file of random bytes quoted by a parser) shown as '?', and at most
/// `max_chars` characters (then "..."). Never a file's contents.
inline std::string printableReply(const std::string& text, std::size_t max_chars = 600)
{
  std::string out;
  for (char c : text)
  {
    if (out.size() >= max_chars)
    {
      out += "...";
      break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  return out;
}

/// ~`name` (std_srvs/Trigger) answered by `body(&message)` on its own thread. `body` must do its
/// slow work (reading files) without holding the lock its data callbacks take, and swap what it
/// built in under that lock. Requests are answered one at a time, in order.
class OffPathTriggerService
{
public:
  OffPathTriggerService(const ros::NodeHandle& pnh, const std::string& name, std::function<bool(std::string*)> body)
    : body_(std::move(body))
  {
    ros::NodeHandle own(pnh);
    own.setCallbackQueue(&queue_);
    server_ = own.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        name, [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          std::string message;
          res.success = body_(&message);
          res.message = printableReply(message);
          return true;
        });
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
  }
  ~OffPathTriggerService()
  {
    spinner_->stop();
    server_.shutdown();
  }
  OffPathTriggerService(const OffPathTriggerService&) = delete;
  OffPathTriggerService& operator=(const OffPathTriggerService&) = delete;

private:
  std::function<bool(std::string*)> body_;
  ros::CallbackQueue queue_;
  ros::ServiceServer server_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_RELOAD_SERVICE_H
