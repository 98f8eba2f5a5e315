#include "engine/learning/replay_buffer.h"

#include <stdexcept>

namespace tb {

ReplayBuffer::ReplayBuffer(int capacity, int state_dim, int action_dim) {
  if (capacity < 1 || state_dim < 1 || action_dim < 1)
    throw std::invalid_argument("ReplayBuffer: capacity and dimensions must be positive");
  states_.resize(capacity, state_dim);
  next_states_.resize(capacity, state_dim);
  actions_.resize(capacity, action_dim);
  rewards_.resize(capacity);
  terminal_.resize(capacity);
}

void ReplayBuffer::add(const Eigen::VectorXd& state, const Eigen::VectorXd& action, double reward,
                       const Eigen::VectorXd& next_state, bool terminal) {
  if (state.size() != states_.cols() || next_state.size() != states_.cols() || action.size() != actions_.cols())
    throw std::invalid_argument("ReplayBuffer::add: state or action of the wrong size");
  states_.row(next_) = state.transpose();
  actions_.row(next_) = action.transpose();
  next_states_.row(next_) = next_state.transpose();
  rewards_[next_] = reward;
  terminal_[next_] = terminal ? 1.0 : 0.0;
  next_ = (next_ + 1) % capacity();
  if (size_ < capacity()) ++size_;
}

void ReplayBuffer::sample(int count, std::mt19937_64& rng, TransitionBatch& out) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  if (out.states.rows() != count || out.states.cols() != states_.cols()) {
    out.states.resize(count, states_.cols());
    out.next_states.resize(count, states_.cols());
  }
  if (out.actions.rows() != count || out.actions.cols() != actions_.cols()) out.actions.resize(count, actions_.cols());
  if (out.rewards.size() != count) {
    out.rewards.resize(count);
    out.terminal.resize(count);
  }
  std::uniform_int_distribution<int> pick(0, size_ - 1);
  for (int i = 0; i < count; ++i) {
    const int k = pick(rng);
    out.states.row(i) = states_.row(k);
    out.actions.row(i) = actions_.row(k);
    out.next_states.row(i) = next_states_.row(k);
    out.rewards[i] = rewards_[k];
    out.terminal[i] = terminal_[k];
  }
}

}  // namespace tb
