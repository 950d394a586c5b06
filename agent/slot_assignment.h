// Decentralized slot agreement: which robot takes which place of the task formation. Every
// robot computes it from the same shared information (the swarm's start states, sorted by id),
// so every robot gets the same answer without a coordinator.
#pragma once

#include <map>
#include <vector>

#include "common/geometry.h"

namespace erc::agent {

// Assigns the formation offsets (slots) to robots so that the sum of squared distances from
// each robot's position, relative to the swarm's centroid, to its slot, relative to the slots'
// centroid, is smallest (Hungarian method, O(n^3)). Such an assignment has no two straight paths
// crossing. `positions` by robot id; returns robot id -> slot index. Ties go to the lower slot
// index for the lower id, so the answer depends on nothing but the inputs.
std::map<int, int> assign_slots(const std::map<int, Vec3>& positions, const std::vector<Vec3>& slots);

}  // namespace erc::agent
