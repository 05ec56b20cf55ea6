// Bounded worker pool.
#include "server/worker_pool.h"

#include <algorithm>
#include <utility>

namespace motiongraph::server {
namespace {

// The pool whose task this thread runs, and whether that task released its
// worker early (ReleaseCurrentTask).
thread_local WorkerPool* t_pool = nullptr;
thread_local bool t_released = false;

}  // namespace

void WorkerPool::ReleaseCurrentTask() {
  if (t_pool == nullptr || t_released) return;
  {
    std::lock_guard<std::mutex> lock(t_pool->mu_);
    --t_pool->busy_;
  }
  t_released = true;
}

WorkerPool::WorkerPool(int threads, int queue_bound)
    : num_threads_(std::max(1, threads)),
      queue_bound_(std::max(0, queue_bound)) {
  threads_.reserve(num_threads_);
  for (int i = 0; i < num_threads_; ++i) {
    threads_.emplace_back([this] { Loop(); });
  }
}

WorkerPool::~WorkerPool() { Stop(); }

bool WorkerPool::TrySubmit(std::function<void()> task,
                           std::function<bool()> abandoned) {
  std::vector<Queued> dropped;  // Destroyed outside the lock.
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return false;
    // Workers not running a task will take queued tasks at once (even those
    // still starting up), so they count as room.
    const int free_workers = num_threads_ - busy_;
    const int room = queue_bound_ + free_workers;
    if (static_cast<int>(queue_.size()) >= room) {
      for (auto it = queue_.begin(); it != queue_.end();) {
        if (it->abandoned && it->abandoned()) {
          dropped.push_back(std::move(*it));
          it = queue_.erase(it);
        } else {
          ++it;
        }
      }
      if (static_cast<int>(queue_.size()) >= room) return false;
    }
    queue_.push_back({std::move(task), std::move(abandoned)});
  }
  cv_.notify_one();
  return true;
}

void WorkerPool::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  std::lock_guard<std::mutex> lock(mu_);
  threads_.clear();
}

int WorkerPool::busy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return busy_;
}

int WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(queue_.size());
}

void WorkerPool::Loop() {
  t_pool = this;
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // Stopping and nothing left to run.
    std::function<void()> task = std::move(queue_.front().task);
    queue_.pop_front();
    ++busy_;
    t_released = false;
    lock.unlock();
    task();
    task = nullptr;  // Release captured state outside the lock.
    lock.lock();
    if (!t_released) --busy_;
  }
}

}  // namespace motiongraph::server
