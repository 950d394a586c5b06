#include "common/dds/dds_node.h"

#include <gtest/gtest.h>

namespace erc::dds {
namespace {

TEST(HeaderStamper, SeqCountsPerStamperFromOne) {
  HeaderStamper stamper(77);
  const wire::Header a = stamper.next(5);
  const wire::Header b = stamper.next(5);
  EXPECT_EQ(a.incarnation, 77u);
  EXPECT_EQ(a.seq, 1u);
  EXPECT_EQ(b.seq, 2u);
  EXPECT_EQ(b.step, 5);
  EXPECT_GT(a.stamp_ns, 0);
  EXPECT_LE(a.stamp_ns, b.stamp_ns);
}

}  // namespace
}  // namespace erc::dds
