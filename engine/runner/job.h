// A background job: work on a worker thread (a long run, a sweep, training)
// with progress, a status line and cancellation. The GUI starts jobs and
// applies their results at its frame's sync point, so it keeps drawing while
// they run; headless code may start one and wait().
//
//   Job job("Run to end", [&](Job::Context& ctx) {
//     while (!done && !ctx.cancelled()) { ...; ctx.progress(fraction); }
//   });
//   ... job.done(), job.progress() ...; job.wait();
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace tb {

// Thrown by a job's work (or a callback deep inside it) to stop at a cancel
// request; the job then ends normally, with no error.
struct JobCancelled {};

class Job {
 public:
  // What the work sees: cancellation requests and a progress sink (thread-safe).
  class Context {
   public:
    bool cancelled() const { return job_.cancel_.load(std::memory_order_relaxed); }
    // The flag itself, for engine loops that take one (TaskSession::runToEnd).
    const std::atomic<bool>* cancelFlag() const { return &job_.cancel_; }
    // fraction in [0, 1]; `status` (optional) replaces the status line.
    void progress(double fraction, const std::string& status = {});

   private:
    friend class Job;
    explicit Context(Job& job) : job_(job) {}
    Job& job_;
  };
  using Work = std::function<void(Context& context)>;

  // Starts `work` on a new thread.
  Job(std::string name, Work work);
  // Cancels and joins.
  ~Job();
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  const std::string& name() const { return name_; }
  double progress() const { return progress_.load(std::memory_order_relaxed); }
  std::string status() const;
  bool done() const { return done_.load(std::memory_order_acquire); }
  bool cancelRequested() const { return cancel_.load(std::memory_order_relaxed); }
  // Asks the work to stop at its next check; returns at once.
  void cancel() { cancel_.store(true, std::memory_order_relaxed); }
  // Blocks until the work returned.
  void wait();
  // The message of an exception the work threw ("" when it returned normally).
  std::string error() const;

 private:
  void run(Work work);

  std::string name_;
  std::atomic<double> progress_{0.0};
  std::atomic<bool> cancel_{false}, done_{false};
  mutable std::mutex mutex_;  // status_ and error_
  std::string status_, error_;
  std::thread thread_;
};

}  // namespace tb
