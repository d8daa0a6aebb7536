#include "ui/evaluation_worker.hpp"

#include <QMetaObject>

namespace fg::ui {

EvaluationWorker::EvaluationWorker(graph::Cache& cache, QObject* parent)
    : QObject(parent), cache_(cache), thread_([this] { run(); }) {}

EvaluationWorker::~EvaluationWorker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    running_.cancel();
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

void EvaluationWorker::submit(std::shared_ptr<graph::Graph> graph, std::vector<graph::Plug> plugs,
                              Done done) {
  bool became_busy = false;
  {
    std::lock_guard lock(mutex_);
    became_busy = outstanding_++ == 0;
    queue_.push_back(Request{std::move(graph), std::move(plugs), std::move(done), {}});
  }
  wake_.notify_one();
  if (became_busy) emit busy_changed(true);
}

void EvaluationWorker::cancel() {
  std::deque<Request> dropped;
  {
    std::lock_guard lock(mutex_);
    running_.cancel();
    dropped.swap(queue_);
    outstanding_ -= static_cast<int>(dropped.size());
  }
  for (const Request& r : dropped) {
    std::vector<graph::EvalResult> results(r.plugs.size());
    for (auto& result : results) result.cancelled = true;
    r.done(results);
  }
  if (!dropped.empty() && !busy()) emit busy_changed(false);
}

bool EvaluationWorker::busy() const {
  std::lock_guard lock(mutex_);
  return outstanding_ > 0;
}

void EvaluationWorker::run() {
  for (;;) {
    Request request;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      request = std::move(queue_.front());
      queue_.pop_front();
      running_ = request.cancel;
    }
    graph::Evaluator evaluator(*request.graph, cache_);
    finish(request, evaluator.evaluate(request.plugs, request.cancel));
  }
}

void EvaluationWorker::finish(const Request& request, std::vector<graph::EvalResult> results) {
  // The results are delivered on the GUI thread; busy() turns false only then, so a caller that
  // sees busy() == false has also seen every result.
  QMetaObject::invokeMethod(
      this,
      [this, done = request.done, results = std::move(results)] {
        {
          std::lock_guard lock(mutex_);
          --outstanding_;
        }
        done(results);
        if (!busy()) emit busy_changed(false);
      },
      Qt::QueuedConnection);
}

}  // namespace fg::ui
