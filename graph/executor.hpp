// Where node computations run. The evaluator spawns a task per ready node into a TaskGroup and
// waits; tasks spawn their dependents as they finish. Three executors: oneTBB (default), a
// plain std::thread pool (sanitizer-friendly: ThreadSanitizer cannot see into Debian's
// uninstrumented TBB) and serial (deterministic, for debugging).
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace fg::graph {

class TaskGroup {
 public:
  virtual ~TaskGroup() = default;
  // May be called from any task of this group as well as from the owner.
  virtual void spawn(std::function<void()> task) = 0;
  // Returns once every spawned task (including tasks spawned by tasks) has finished. Waiting
  // from inside a task (a nested graph) is allowed: the waiter helps run queued work.
  virtual void wait() = 0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::unique_ptr<TaskGroup> make_group() = 0;
  virtual std::string name() const = 0;
  virtual int concurrency() const = 0;
};

// threads <= 0: all hardware threads.
std::unique_ptr<Executor> make_tbb_executor(int threads = 0);
std::unique_ptr<Executor> make_thread_pool_executor(int threads = 0);
std::unique_ptr<Executor> make_serial_executor();

// Process-wide TBB executor with the default thread count.
Executor& default_executor();

}  // namespace fg::graph
