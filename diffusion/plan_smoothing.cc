#include "diffusion/plan_smoothing.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace g2dp {

void SmoothPlanPoses(EgoCentricStates* states, double lambda) {
  const Eigen::Index t = states->rows() - 1;  // free poses 1..T
  if (!(lambda > 0.0) || t < 2) return;
  // Second differences r_j = q_{j+1} - 2 q_j + q_{j-1}, j = 1..T-1, over q_0..q_T.
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(t - 1, t + 1);
  for (Eigen::Index j = 1; j < t; ++j) d.row(j - 1).segment(j - 1, 3) << 1.0, -2.0, 1.0;
  const Eigen::MatrixXd free = d.rightCols(t);
  const Eigen::MatrixXd normal = Eigen::MatrixXd::Identity(t, t) + lambda * free.transpose() * free;
  const Eigen::LDLT<Eigen::MatrixXd> solver(normal);
  const Eigen::VectorXd pull = lambda * free.transpose() * d.col(0);
  for (int c = 0; c < 4; ++c) {
    const Eigen::VectorXd rhs = states->col(c).tail(t) - pull * (*states)(0, c);
    states->col(c).tail(t) = solver.solve(rhs);
  }
  for (Eigen::Index k = 1; k <= t; ++k) {
    const double norm = std::hypot((*states)(k, 2), (*states)(k, 3));
    if (norm > 0.0) states->block<1, 2>(k, 2) /= norm;
  }
}

}  // namespace g2dp
