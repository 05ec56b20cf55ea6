// A fixed pool of worker threads with a bounded queue, for searches: gRPC's
// threads never run a search, and a busy server refuses work at once instead
// of queueing without bound.
//
// Capacity is `threads` running tasks plus `queue_bound` waiting ones.
// TrySubmit never blocks: it returns false when both are full, and the caller
// answers RESOURCE_EXHAUSTED. Tasks run in submission order. Stop() refuses
// new tasks, lets the workers finish every task already accepted (a task
// whose stream is gone returns at once), and joins them.
#ifndef MOTIONGRAPH_SERVER_WORKER_POOL_H_
#define MOTIONGRAPH_SERVER_WORKER_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace motiongraph::server {

class WorkerPool {
 public:
  // threads >= 1, queue_bound >= 0.
  WorkerPool(int threads, int queue_bound);
  ~WorkerPool();  // Stop().
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Accepts `task` if a worker is idle or the queue has room; false when the
  // pool is full or stopped. `abandoned` (optional) says that a queued task
  // no longer needs to run (its stream is gone): such tasks are dropped when
  // the queue is full instead of taking room from live ones.
  bool TrySubmit(std::function<void()> task,
                 std::function<bool()> abandoned = {});

  // Idempotent; blocks until every accepted task has run.
  void Stop();

  // Called by a running task that is about to end (its result handed over,
  // only its captured state left to free): its worker counts as free from
  // now on, so a task submitted next is accepted and runs as soon as a worker
  // loops back. Without it a client starting its next session the moment the
  // last one ended could be refused for a worker still freeing the old one.
  // Once per task; a no-op outside a pool's task.
  static void ReleaseCurrentTask();

  int threads() const { return num_threads_; }
  int queue_bound() const { return queue_bound_; }
  int busy() const;    // Tasks running now.
  int queued() const;  // Tasks waiting for a worker.

 private:
  void Loop();

  const int num_threads_;
  const int queue_bound_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  struct Queued {
    std::function<void()> task;
    std::function<bool()> abandoned;
  };
  std::deque<Queued> queue_;
  int busy_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_WORKER_POOL_H_
