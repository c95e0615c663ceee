// ExactStampPairing: features and estimates of the same image meet once, whatever their order.
#include <vector>

#include <boost/make_shared.hpp>
#include <gtest/gtest.h>

#include "fuzzy_visual_servo/ros/exact_stamp_pairing.h"

namespace fuzzy_visual_servo
{
namespace
{
struct Stamped
{
  struct
  {
    ros::Time stamp;
  } header;
  int id = 0;
};
struct A : Stamped
{
};
struct B : Stamped
{
};

template <class M>
boost::shared_ptr<const M> at(double t, int id = 0)
{
  auto m = boost::make_shared<M>();
  m->header.stamp = ros::Time(t);
  m->id = id;
  return m;
}

using Pairing = ExactStampPairing<A, B>;

TEST(ExactStampPairing, MessagesOfTheSameStampPairOnceInEitherOrder)
{
  Pairing p;
  EXPECT_FALSE(p.addFirst(at<A>(1.0, 1)).pair);
  const Pairing::Arrival a = p.addSecond(at<B>(1.0, 2));
  ASSERT_TRUE(a.pair);
  EXPECT_EQ(a.pair->first->id, 1);
  EXPECT_EQ(a.pair->second->id, 2);
  EXPECT_FALSE(p.addSecond(at<B>(2.0, 3)).pair);
  const Pairing::Arrival b = p.addFirst(at<A>(2.0, 4));
  ASSERT_TRUE(b.pair);
  EXPECT_EQ(b.pair->first->id, 4);
  EXPECT_EQ(b.pair->second->id, 3);
  EXPECT_EQ(p.waitingFirst() + p.waitingSecond(), 0u);
}

TEST(ExactStampPairing, APairMakesEverythingOlderDeadAndAFullQueueDropsTheOldest)
{
  Pairing p(3);
  p.addFirst(at<A>(1.0));
  p.addFirst(at<A>(2.0));
  p.addSecond(at<B>(1.5));  // never paired: no A at 1.5
  ASSERT_TRUE(p.addSecond(at<B>(2.0)).pair);
  EXPECT_EQ(p.waitingFirst(), 0u);   // A at 1.0 died with the pair at 2.0
  EXPECT_EQ(p.waitingSecond(), 0u);  // B at 1.5 too
  for (double t : { 3.0, 4.0, 5.0 })
    EXPECT_FALSE(p.addFirst(at<A>(t)).dropped);
  const Pairing::Arrival overflow = p.addFirst(at<A>(6.0));
  ASSERT_TRUE(overflow.dropped);
  EXPECT_EQ(*overflow.dropped, ros::Time(3.0));
  EXPECT_FALSE(p.addSecond(at<B>(3.0)).pair);  // dropped: never paired
  EXPECT_TRUE(p.addSecond(at<B>(6.0)).pair);
}

TEST(ExactStampPairing, AClockThatGoesBackDropsWhatItsTopicHadWaitingAndPairsOnFromThere)
{
  Pairing p;
  p.addFirst(at<A>(10.0));
  p.addFirst(at<A>(11.0));
  const Pairing::Arrival back = p.addFirst(at<A>(0.5));
  EXPECT_TRUE(back.clock_went_back);
  EXPECT_EQ(p.waitingFirst(), 1u);
  const Pairing::Arrival other = p.addSecond(at<B>(0.5));
  EXPECT_FALSE(other.clock_went_back);  // the second topic's clock has not gone back yet
  EXPECT_TRUE(other.pair);
}

}  // namespace
}  // namespace fuzzy_visual_servo
