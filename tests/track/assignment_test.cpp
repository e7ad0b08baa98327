#include "twinsight/track/assignment.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace twinsight::track {
namespace {

double total(const Eigen::MatrixXd& c, const std::vector<int>& a) {
  double s = 0.0;
  for (int i = 0; i < static_cast<int>(a.size()); ++i) {
    if (a[i] >= 0) s += c(i, a[i]);
  }
  return s;
}

// Brute force over all injections of the smaller side into the larger.
double brute(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  const int m = static_cast<int>(c.cols());
  const bool wide = n <= m;
  const int small = wide ? n : m;
  const int big = wide ? m : n;
  std::vector<int> perm(big);
  std::iota(perm.begin(), perm.end(), 0);
  double best = 1e300;
  do {
    double s = 0.0;
    for (int k = 0; k < small; ++k) s += wide ? c(k, perm[k]) : c(perm[k], k);
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void check_valid(const Eigen::MatrixXd& c, const std::vector<int>& a) {
  ASSERT_EQ(static_cast<int>(a.size()), c.rows());
  std::vector<int> used(c.cols(), 0);
  int pairs = 0;
  for (int col : a) {
    if (col < 0) continue;
    ASSERT_LT(col, c.cols());
    EXPECT_EQ(used[col]++, 0) << "column assigned twice";
    ++pairs;
  }
  EXPECT_EQ(pairs, std::min(c.rows(), c.cols()));
}

TEST(Assignment, Empty) {
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_EQ(solve_assignment(Eigen::MatrixXd(3, 0)), (std::vector<int>{-1, -1, -1}));
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 4)).empty());
}

TEST(Assignment, OneRow) {
  Eigen::MatrixXd c(1, 4);
  c << 5, 2, 7, 3;
  EXPECT_EQ(solve_assignment(c), (std::vector<int>{1}));
  Eigen::MatrixXd t = c.transpose();
  EXPECT_EQ(solve_assignment(t), (std::vector<int>{-1, 0, -1, -1}));
}

TEST(Assignment, KnownSquare) {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3, 2, 0, 5, 3, 2, 2;
  const auto a = solve_assignment(c);
  EXPECT_DOUBLE_EQ(total(c, a), 5.0);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, AllTies) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Constant(4, 6, 1.5);
  const auto a = solve_assignment(c);
  check_valid(c, a);
  EXPECT_DOUBLE_EQ(total(c, a), 6.0);
}

TEST(Assignment, NegativeCosts) {
  Eigen::MatrixXd c(2, 2);
  c << -1, -10, -3, -2;
  const auto a = solve_assignment(c);
  EXPECT_DOUBLE_EQ(total(c, a), -13.0);
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> dim(1, 7);
  std::uniform_real_distribution<double> val(-5.0, 20.0);
  std::uniform_int_distribution<int> small_int(0, 3);  // many ties
  for (int trial = 0; trial < 600; ++trial) {
    const int n = dim(rng);
    const int m = dim(rng);
    Eigen::MatrixXd c(n, m);
    const bool ties = trial % 3 == 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < m; ++j) c(i, j) = ties ? small_int(rng) : val(rng);
    }
    const auto a = solve_assignment(c);
    check_valid(c, a);
    EXPECT_NEAR(total(c, a), brute(c), 1e-9) << "trial " << trial << " n=" << n << " m=" << m;
  }
}

TEST(Assignment, LargeRectangularIsValid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> val(0.0, 1.0);
  Eigen::MatrixXd c(60, 40);
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 40; ++j) c(i, j) = val(rng);
  }
  const auto a = solve_assignment(c);
  check_valid(c, a);
  // Transposed problem has the same optimum.
  const auto b = solve_assignment(c.transpose());
  EXPECT_NEAR(total(c, a), total(c.transpose(), b), 1e-9);
}

}  // namespace
}  // namespace twinsight::track
