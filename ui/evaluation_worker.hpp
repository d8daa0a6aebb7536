// Evaluation off the GUI thread: one worker thread runs queued requests (a full evaluation, or
// the inspector's fetch of a few cached values) through graph::Evaluator, one at a time, and
// hands each result back on the GUI thread. Edits need no help here: the engine cancels the
// evaluations of a graph before applying an edit to it.
#pragma once

#include <QObject>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "graph/cache.hpp"
#include "graph/evaluator.hpp"

namespace fg::ui {

class EvaluationWorker : public QObject {
  Q_OBJECT
 public:
  using Done = std::function<void(const std::vector<graph::EvalResult>&)>;

  explicit EvaluationWorker(graph::Cache& cache, QObject* parent = nullptr);
  ~EvaluationWorker() override;  // cancels what runs, drops what waits, joins the thread

  // Evaluates `plugs` of `graph` on the worker thread; `done` runs on this object's thread with
  // one result per plug (all cancelled if cancel() came first).
  void submit(std::shared_ptr<graph::Graph> graph, std::vector<graph::Plug> plugs, Done done);
  // Cancels the running request and every queued one.
  void cancel();
  bool busy() const;

 signals:
  void busy_changed(bool busy);

 private:
  struct Request {
    std::shared_ptr<graph::Graph> graph;
    std::vector<graph::Plug> plugs;
    Done done;
    graph::CancelToken cancel;
  };
  void run();
  void finish(const Request& request, std::vector<graph::EvalResult> results);

  graph::Cache& cache_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Request> queue_;
  graph::CancelToken running_;
  int outstanding_ = 0;  // submitted and not yet delivered
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace fg::ui
