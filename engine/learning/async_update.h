// A training update on a worker thread with a completion handle: the caller keeps
// working (drawing frames, taking taught frames) and polls ready(), then take()s the
// result and swaps it in at its own sync point. The work runs on its own copy of
// the model, so the result is the same whenever it is polled or taken.
//
//   AsyncUpdate<PpoUpdateResult> job = trainer.updateAsync(states, actions, rewards);
//   ... each frame: if (job.ready()) trainer = std::move(job.take().trainer);
//
// Any copyable work fits: StartAsync([copy = vae_trainer, data] () mutable {
// copy.trainEpoch(data); return copy; }).
#pragma once

#include <chrono>
#include <future>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace tb {

template <class T>
class AsyncUpdate {
 public:
  AsyncUpdate() = default;
  explicit AsyncUpdate(std::future<T> future) : future_(std::move(future)) {}

  // Started and not yet taken.
  bool valid() const { return future_.valid(); }

  // Finished (with a result or an exception). Never blocks.
  bool ready() const {
    return future_.valid() && future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  }

  void wait() const {
    if (future_.valid()) future_.wait();
  }

  // Waits if needed, then hands over the result (or rethrows the worker's
  // exception); valid() is false afterwards.
  T take() {
    if (!future_.valid()) throw std::logic_error("AsyncUpdate::take: nothing to take");
    return future_.get();
  }

  // Destroying an unfinished update waits for it (the worker owns its copy).

 private:
  std::future<T> future_;
};

// Runs `work()` on a new worker thread.
template <class F>
AsyncUpdate<std::invoke_result_t<std::decay_t<F>&>> StartAsync(F&& work) {
  using T = std::invoke_result_t<std::decay_t<F>&>;
  return AsyncUpdate<T>(std::async(std::launch::async, std::forward<F>(work)));
}

}  // namespace tb
