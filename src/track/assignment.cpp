#include "twinsight/track/assignment.hpp"

#include "lap_impl.hpp"

namespace twinsight::track {

std::vector<int> solve_assignment(const Eigen::MatrixXd& cost) {
  return detail::solve_assignment_impl(cost);
}

}  // namespace twinsight::track
