#include "agent/slot_assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace erc::agent {
namespace {

double total_cost(const std::map<int, Vec3>& pos, const std::vector<Vec3>& slots, const std::map<int, int>& a) {
  Vec3 c = Vec3::Zero(), sc = Vec3::Zero();
  for (const auto& [id, p] : pos) c += p;
  for (const Vec3& s : slots) sc += s;
  c /= pos.size();
  sc /= slots.size();
  double sum = 0;
  for (const auto& [id, slot] : a) sum += ((pos.at(id) - c) - (slots[slot] - sc)).squaredNorm();
  return sum;
}

TEST(SlotAssignment, SwappedRobotsGetSwappedSlots) {
  const std::vector<Vec3> slots = {Vec3(1, 0, 0), Vec3(-1, 0, 0)};
  // Robot 0 stands where slot 1 is and robot 1 where slot 0 is.
  const auto a = assign_slots({{0, Vec3(-1, 5, 0)}, {1, Vec3(1, 5, 0)}}, slots);
  EXPECT_EQ(a.at(0), 1);
  EXPECT_EQ(a.at(1), 0);
}

TEST(SlotAssignment, OptimalAgainstBruteForce) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-3, 3);
  const std::vector<Vec3> slots = {Vec3(1, 0, 0), Vec3(-1, 1, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0), Vec3(-1, -1, 0)};
  for (int trial = 0; trial < 200; ++trial) {
    std::map<int, Vec3> pos;
    for (int id : {4, 9, 2, 7, 5}) pos[id] = Vec3(u(gen), u(gen), 0);
    const auto a = assign_slots(pos, slots);
    // Every slot once.
    std::vector<int> used;
    for (const auto& [id, s] : a) used.push_back(s);
    std::sort(used.begin(), used.end());
    EXPECT_EQ(used, (std::vector<int>{0, 1, 2, 3, 4}));
    // No permutation is cheaper.
    std::vector<int> perm = {0, 1, 2, 3, 4}, ids = {2, 4, 5, 7, 9};
    double best = 1e300;
    do {
      std::map<int, int> p;
      for (int i = 0; i < 5; ++i) p[ids[i]] = perm[i];
      best = std::min(best, total_cost(pos, slots, p));
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(total_cost(pos, slots, a), best, 1e-9);
  }
}

TEST(SlotAssignment, SameAnswerWhateverTheMapOrder) {
  const std::vector<Vec3> slots = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
  std::map<int, Vec3> a = {{0, Vec3(0, 0, 0)}, {1, Vec3(0, 2, 0)}, {2, Vec3(1, 1, 0)}};
  std::map<int, Vec3> b;
  for (auto it = a.rbegin(); it != a.rend(); ++it) b.insert(*it);
  EXPECT_EQ(assign_slots(a, slots), assign_slots(b, slots));
}

}  // namespace
}  // namespace erc::agent
