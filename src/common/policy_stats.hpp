// Statistics of softmax policies over a set of states, as logged in every results file.
// Policies are given as log-probability matrices: one column per state, one row per action.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace micarl {

// Column-wise log-softmax of `logits` (actions x states), numerically stable.
inline void log_softmax_columns(const Eigen::Ref<const Eigen::MatrixXf>& logits, Eigen::Ref<Eigen::MatrixXf> log_probs) {
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    const float top = logits.col(j).maxCoeff();
    const float log_sum = std::log((logits.col(j).array() - top).exp().sum());
    log_probs.col(j) = logits.col(j).array() - top - log_sum;
  }
}

// Mean over states of H(pi(.|s)) / log|A|: 0 for a deterministic policy, 1 for the uniform one.
inline double mean_normalized_entropy(const Eigen::Ref<const Eigen::MatrixXf>& log_probs) {
  const double log_actions = std::log(static_cast<double>(log_probs.rows()));
  double total = 0;
  for (Eigen::Index j = 0; j < log_probs.cols(); ++j) {
    double h = 0;
    for (Eigen::Index a = 0; a < log_probs.rows(); ++a) {
      const double lp = log_probs(a, j);
      if (std::isfinite(lp)) h -= std::exp(lp) * lp;
    }
    total += h / log_actions;
  }
  return log_probs.cols() ? total / log_probs.cols() : 0;
}

// Mean over states of KL(new || old) = sum_a new(a) (log new(a) - log old(a)), summed over the
// actions (not averaged) and without any smoothing constant. (The authors' code divided by |A|
// and added 1e-12 to both probability vectors; REPRODUCE.md says which convention figures use.)
inline double mean_kl(const Eigen::Ref<const Eigen::MatrixXf>& log_new, const Eigen::Ref<const Eigen::MatrixXf>& log_old) {
  double total = 0;
  for (Eigen::Index j = 0; j < log_new.cols(); ++j)
    for (Eigen::Index a = 0; a < log_new.rows(); ++a) {
      const double lp = log_new(a, j);
      if (std::isfinite(lp)) total += std::exp(lp) * (lp - static_cast<double>(log_old(a, j)));
    }
  return log_new.cols() ? total / log_new.cols() : 0;
}

}  // namespace micarl
