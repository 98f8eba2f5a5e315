// A fixed-capacity ring buffer of transitions (s, a, r, s', terminal) for
// off-policy learners such as DDPG. Storage is allocated once; adding and sampling
// do not allocate (sample() fills the caller's buffers).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace tb {

struct TransitionBatch {
  Eigen::MatrixXd states, actions, next_states;  // rows: samples
  Eigen::VectorXd rewards, terminal;              // terminal: 1 where the episode ended, else 0
};

class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int state_dim, int action_dim);

  int capacity() const { return static_cast<int>(states_.rows()); }
  int size() const { return size_; }

  // Adds one transition, overwriting the oldest once full.
  void add(const Eigen::VectorXd& state, const Eigen::VectorXd& action, double reward,
           const Eigen::VectorXd& next_state, bool terminal);

  // `count` transitions drawn uniformly with replacement (needs size() > 0), into
  // `out` (resized only when its shape differs).
  void sample(int count, std::mt19937_64& rng, TransitionBatch& out) const;

 private:
  Eigen::MatrixXd states_, actions_, next_states_;
  Eigen::VectorXd rewards_, terminal_;
  int size_ = 0;
  int next_ = 0;
};

}  // namespace tb
