// The allocation budget of a decoded bag message (private to src/ros): containers that refuse
// to allocate, in all, more than an honest message of that size could need.
#ifndef FUZZY_VISUAL_SERVO_SRC_ROS_BAG_BUDGET_H
#define FUZZY_VISUAL_SERVO_SRC_ROS_BAG_BUDGET_H

#include <cstddef>
#include <new>

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace detail
{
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
inline thread_local AllocationBudget* budget = nullptr;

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
}  // namespace detail
}  // namespace bag_io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_ROS_BAG_BUDGET_H
