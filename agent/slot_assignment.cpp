#include "agent/slot_assignment.h"

#include <limits>
#include <stdexcept>

namespace erc::agent {
namespace {

// Minimum-cost perfect matching of a square cost matrix (rows to columns); row -> column.
std::vector<int> hungarian(const std::vector<std::vector<double>>& cost) {
  const int n = static_cast<int>(cost.size());
  const double inf = std::numeric_limits<double>::infinity();
  // Potentials and the matching in the 1-based form of the classic shortest-augmenting-path method.
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> match_col(n + 1, 0), way(n + 1, 0);
  for (int row = 1; row <= n; ++row) {
    match_col[0] = row;
    int col0 = 0;
    std::vector<double> min_to(n + 1, inf);
    std::vector<bool> used(n + 1, false);
    do {
      used[col0] = true;
      const int r = match_col[col0];
      double delta = inf;
      int col1 = 0;
      for (int c = 1; c <= n; ++c) {
        if (used[c]) continue;
        const double reduced = cost[r - 1][c - 1] - u[r] - v[c];
        if (reduced < min_to[c]) min_to[c] = reduced, way[c] = col0;
        if (min_to[c] < delta) delta = min_to[c], col1 = c;
      }
      for (int c = 0; c <= n; ++c) {
        if (used[c]) {
          u[match_col[c]] += delta;
          v[c] -= delta;
        } else {
          min_to[c] -= delta;
        }
      }
      col0 = col1;
    } while (match_col[col0] != 0);
    do {
      const int col1 = way[col0];
      match_col[col0] = match_col[col1];
      col0 = col1;
    } while (col0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int c = 1; c <= n; ++c) row_to_col[match_col[c] - 1] = c - 1;
  return row_to_col;
}

}  // namespace

std::map<int, int> assign_slots(const std::map<int, Vec3>& positions, const std::vector<Vec3>& slots) {
  if (positions.size() != slots.size()) throw std::invalid_argument("assign_slots: one slot per robot");
  const std::size_t n = slots.size();
  std::map<int, int> out;
  if (n == 0) return out;
  Vec3 centre = Vec3::Zero(), slot_centre = Vec3::Zero();
  for (const auto& [id, p] : positions) centre += p;
  for (const Vec3& s : slots) slot_centre += s;
  centre /= static_cast<double>(n);
  slot_centre /= static_cast<double>(n);
  std::vector<int> ids;
  std::vector<std::vector<double>> cost;
  for (const auto& [id, p] : positions) {  // by id
    ids.push_back(id);
    std::vector<double> row;
    for (const Vec3& s : slots) row.push_back(((p - centre) - (s - slot_centre)).squaredNorm());
    cost.push_back(std::move(row));
  }
  const std::vector<int> col = hungarian(cost);
  for (std::size_t i = 0; i < n; ++i) out[ids[i]] = col[i];
  return out;
}

}  // namespace erc::agent
