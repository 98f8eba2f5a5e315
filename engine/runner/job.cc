#include "engine/runner/job.h"

#include <algorithm>
#include <exception>

namespace tb {

void Job::Context::progress(double fraction, const std::string& status) {
  job_.progress_.store(std::clamp(fraction, 0.0, 1.0), std::memory_order_relaxed);
  if (!status.empty()) {
    std::lock_guard<std::mutex> lock(job_.mutex_);
    job_.status_ = status;
  }
}

Job::Job(std::string name, Work work) : name_(std::move(name)) {
  thread_ = std::thread([this, w = std::move(work)]() mutable { run(std::move(w)); });
}

Job::~Job() {
  cancel();
  wait();
}

void Job::run(Work work) {
  Context ctx(*this);
  try {
    work(ctx);
  } catch (const JobCancelled&) {  // stopped early on request: not an error
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = e.what();
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = "unknown error";
  }
  done_.store(true, std::memory_order_release);
}

void Job::wait() {
  if (thread_.joinable()) thread_.join();
}

std::string Job::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::string Job::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace tb
