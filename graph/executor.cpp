#include "graph/executor.hpp"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace fg::graph {
namespace {

int hardware_threads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

// --- oneTBB -------------------------------------------------------------------------------

class TbbGroup final : public TaskGroup {
 public:
  explicit TbbGroup(tbb::task_arena& arena) : arena_(arena) {}
  // tbb::task_group's destructor may throw; ours waits first so it never has a reason to.
  ~TbbGroup() noexcept override { wait(); }
  void spawn(std::function<void()> task) override {
    arena_.execute([&] { group_.run(std::move(task)); });
  }
  void wait() override {
    arena_.execute([&] { group_.wait(); });
  }

 private:
  tbb::task_arena& arena_;
  tbb::task_group group_;
};

class TbbExecutor final : public Executor {
 public:
  explicit TbbExecutor(int threads) : arena_(threads > 0 ? threads : hardware_threads()) {}
  std::unique_ptr<TaskGroup> make_group() override { return std::make_unique<TbbGroup>(arena_); }
  std::string name() const override { return "tbb"; }
  int concurrency() const override { return arena_.max_concurrency(); }

 private:
  mutable tbb::task_arena arena_;
};

// --- std::thread pool -----------------------------------------------------------------------

class ThreadPool;

struct PoolTask {
  std::function<void()> run;
  std::atomic<int>* outstanding;  // of the group that spawned it
};

class ThreadPool {
 public:
  explicit ThreadPool(int threads) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~ThreadPool() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  int size() const { return static_cast<int>(workers_.size()); }

  void push(PoolTask task) {
    task.outstanding->fetch_add(1, std::memory_order_relaxed);
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(task));
    }
    wake_.notify_all();
  }

  // Runs queued tasks (any group's) until `outstanding` reaches zero.
  void help_until_done(std::atomic<int>& outstanding) {
    std::unique_lock lock(mutex_);
    while (outstanding.load(std::memory_order_acquire) > 0) {
      if (!queue_.empty()) {
        run_front(lock);
      } else {
        wake_.wait(lock);
      }
    }
  }

 private:
  void work() {
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      run_front(lock);
    }
  }

  // Pops and runs the oldest task with the lock released; wakes waiters when it ends.
  void run_front(std::unique_lock<std::mutex>& lock) {
    PoolTask task = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    task.run();
    task.run = nullptr;  // destroy captures before signalling completion
    lock.lock();
    task.outstanding->fetch_sub(1, std::memory_order_acq_rel);
    wake_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<PoolTask> queue_;
  std::vector<std::thread> workers_;
  bool stopping_ = false;
};

class PoolGroup final : public TaskGroup {
 public:
  explicit PoolGroup(ThreadPool& pool) : pool_(pool) {}
  ~PoolGroup() override { pool_.help_until_done(outstanding_); }
  void spawn(std::function<void()> task) override {
    pool_.push(PoolTask{std::move(task), &outstanding_});
  }
  void wait() override { pool_.help_until_done(outstanding_); }

 private:
  ThreadPool& pool_;
  std::atomic<int> outstanding_{0};
};

class ThreadPoolExecutor final : public Executor {
 public:
  // The waiting caller also runs tasks, so threads - 1 workers give `threads` in flight.
  explicit ThreadPoolExecutor(int threads)
      : pool_(std::max(0, (threads > 0 ? threads : hardware_threads()) - 1)) {}
  std::unique_ptr<TaskGroup> make_group() override { return std::make_unique<PoolGroup>(pool_); }
  std::string name() const override { return "threads"; }
  int concurrency() const override { return pool_.size() + 1; }

 private:
  ThreadPool pool_;
};

// --- serial --------------------------------------------------------------------------------

class SerialGroup final : public TaskGroup {
 public:
  void spawn(std::function<void()> task) override { queue_.push_back(std::move(task)); }
  void wait() override {
    while (!queue_.empty()) {
      auto task = std::move(queue_.front());
      queue_.pop_front();
      task();
    }
  }

 private:
  std::deque<std::function<void()>> queue_;
};

class SerialExecutor final : public Executor {
 public:
  std::unique_ptr<TaskGroup> make_group() override { return std::make_unique<SerialGroup>(); }
  std::string name() const override { return "serial"; }
  int concurrency() const override { return 1; }
};

}  // namespace

std::unique_ptr<Executor> make_tbb_executor(int threads) {
  return std::make_unique<TbbExecutor>(threads);
}
std::unique_ptr<Executor> make_thread_pool_executor(int threads) {
  return std::make_unique<ThreadPoolExecutor>(threads);
}
std::unique_ptr<Executor> make_serial_executor() {
  return std::make_unique<SerialExecutor>();
}

Executor& default_executor() {
  static const std::unique_ptr<Executor> executor = make_tbb_executor();
  return *executor;
}

}  // namespace fg::graph
