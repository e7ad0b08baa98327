// Linear assignment for rectangular cost matrices. Pure; thread-compatible.
#pragma once
#include <vector>

#include <Eigen/Core>

namespace twinsight::track {

/// Minimum-cost assignment of rows to columns (n x m, any n, m; finite costs).
/// Returns, for each row, the assigned column or -1 when the row is left
/// unassigned (only when n > m). Exactly min(n, m) pairs are assigned.
/// Shortest augmenting paths (Hungarian / Jonker-Volgenant), O(min^2 max).
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost);

}  // namespace twinsight::track
