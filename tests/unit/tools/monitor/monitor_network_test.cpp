#include "tools/monitor/network_view.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc::monitor {
namespace {

faults::LinkCounts counts(std::uint64_t sent, std::uint64_t delivered, std::uint64_t dropped,
                          std::uint64_t partitioned = 0) {
  faults::LinkCounts c;
  c.sent = sent, c.delivered = delivered, c.dropped = dropped, c.partitioned = partitioned;
  return c;
}

TEST(MonitorNetwork, LossOverTheLastReportInterval) {
  const faults::LinkCounts before = counts(100, 90, 10);
  const LinkView v = link_view(2, {3, counts(140, 120, 20), 0.1}, &before);
  EXPECT_EQ(v.from, 3);
  EXPECT_EQ(v.to, 2);
  EXPECT_EQ(v.sent, 140u);
  EXPECT_DOUBLE_EQ(v.loss_recent, 0.25);  // 10 of 40
  EXPECT_DOUBLE_EQ(v.age_s, 0.1);
  EXPECT_FALSE(v.cut);
  // Nothing sent in the interval: no loss to speak of.
  const faults::LinkCounts same = counts(140, 120, 20);
  EXPECT_TRUE(std::isnan(link_view(2, {3, same, 0.6}, &same).loss_recent));
  // No previous report: since the start.
  EXPECT_DOUBLE_EQ(link_view(2, {3, counts(10, 9, 1), 0.0}, nullptr).loss_recent, 0.1);
}

TEST(MonitorNetwork, ACutLinkIsPartitionedWithNothingDelivered) {
  const faults::LinkCounts before = counts(100, 100, 0);
  LinkView v = link_view(0, {4, counts(110, 100, 10, 10), 0.5}, &before);
  EXPECT_TRUE(v.cut);
  EXPECT_DOUBLE_EQ(v.loss_recent, 1.0);
  // Partitioned part of the interval, but something came through: not cut.
  v = link_view(0, {4, counts(110, 103, 7, 7), 0.05}, &before);
  EXPECT_FALSE(v.cut);
  // All lost, none to a partition (plain loss): not cut either.
  v = link_view(0, {4, counts(110, 100, 10, 0), 0.5}, &before);
  EXPECT_FALSE(v.cut);
  EXPECT_DOUBLE_EQ(v.loss_recent, 1.0);
}

TEST(MonitorNetwork, CountsBelowThePreviousOnesCountFromZero) {
  const faults::LinkCounts before = counts(500, 400, 100);
  const LinkView v = link_view(0, {1, counts(10, 5, 5), 0.0}, &before);
  EXPECT_DOUBLE_EQ(v.loss_recent, 0.5);
}

TEST(MonitorNetwork, ShortTextsOfRulesAndPartitions) {
  faults::LinkRule r;
  r.loss = 0.2;
  EXPECT_EQ(short_text(r), "loss 0.2 * -> *");
  r.from = faults::EndpointSet::of({3});
  r.to = faults::EndpointSet::of({0, faults::kWorld});
  r.delay_ms = 100;
  r.jitter_ms = 20;
  r.duplicate = 0.05;
  EXPECT_EQ(short_text(r), "loss 0.2 delay 100+-20ms dup 0.05 3 -> [0,W]");
  faults::Partition p;
  p.groups = {{0, 1}, {2, 3, 4}};
  EXPECT_EQ(short_text(p), "partition [0,1]|[2,3,4]");
}

TEST(MonitorNetwork, FaultsOpenAtATime) {
  faults::NetworkFaults net;
  faults::LinkRule always;
  always.loss = 0.1;
  faults::LinkRule later;
  later.loss = 0.5;
  later.window = {10.0, 15.0};
  net.links = {always, later};
  faults::Partition p;
  p.groups = {{0}, {1}};
  p.window = {12.0, 20.0};
  net.partitions = {p};
  const std::vector<FaultWindow> scheduled = fault_windows(net);
  ASSERT_EQ(scheduled.size(), 3u);
  const std::vector<LiveFault> live = {{"live a", 11.0, -1.0}, {"live b", 0.0, 11.0}};
  using Names = std::vector<std::string>;
  EXPECT_EQ(faults_open_at(scheduled, live, 0.0), (Names{"loss 0.1 * -> *", "live b"}));
  EXPECT_EQ(faults_open_at(scheduled, live, 10.0), (Names{"loss 0.1 * -> *", "loss 0.5 * -> *", "live b"}));
  EXPECT_EQ(faults_open_at(scheduled, live, 12.0),
            (Names{"loss 0.1 * -> *", "loss 0.5 * -> *", "partition [0]|[1]", "live a"}));
  // Windows are [at, until): at 15 the later rule is closed; a live fault without end stays.
  EXPECT_EQ(faults_open_at(scheduled, live, 15.0), (Names{"loss 0.1 * -> *", "partition [0]|[1]", "live a"}));
  EXPECT_EQ(faults_open_at(scheduled, live, 1000.0), (Names{"loss 0.1 * -> *", "live a"}));
}

TEST(MonitorNetwork, JoinedToAWidth) {
  const std::vector<std::string> items = {"loss 0.2 * -> *", "partition [0,1]|[2,3,4]"};
  EXPECT_EQ(join_to_width(items, 80), "loss 0.2 * -> * | partition [0,1]|[2,3,4]");
  EXPECT_EQ(join_to_width(items, 20), "loss 0.2 * -> * |...");
  EXPECT_EQ(join_to_width(items, 20).size(), 20u);
}

}  // namespace
}  // namespace erc::monitor
