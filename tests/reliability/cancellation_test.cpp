// Cancellation under load: the sample's supplemental graph (the whole paper on a 12-frame sample)
// is cancelled at random points 100 times — after a random delay, or at a random node state change
// reported from a worker thread — and after each, the next uninterrupted evaluation on the same
// cache must give bit-identical output values and exported bytes (report.json up to its wall-clock
// cook times) to a reference run on a fresh cache. A cancelled node must never leave a partial
// value in the cache.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "graph/evaluator.hpp"
#include "graph/executor.hpp"
#include "tests/reliability/repeat_count.hpp"
#include "tests/support/sample_graph.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A 12-frame sample of its own (the shared 40-frame one makes every round read 95 OBJs).
const fs::path& small_sample_root() {
  static const fs::path root = testing::write_sample_root("reliability_cancel", 12);
  return root;
}

class SmallSampleCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(small_sample_root(), ec);
  }
};

const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new SmallSampleCleanup);
// 100 rounds; FACEGRAPH_CANCEL_ROUNDS lowers it for the sanitizer stage (ASan makes a round 5x
// slower).
int cancellation_rounds() {
  return testing::repeat_count("FACEGRAPH_CANCEL_ROUNDS", 100);
}
const std::vector<std::string> kValues = {"BaseSolve.weights", "Sculpt.target",
                                          "FinalSolve.weights", "Report.report"};
const std::vector<std::string> kExports = {"ExportRig", "ExportShapes", "ExportWeights",
                                           "ExportBaseWeights", "ExportReport"};

// Cancels the evaluator at the n-th node state change (counted across worker threads).
class CancelAtStateChange : public graph::GraphObserver {
 public:
  explicit CancelAtStateChange(graph::Evaluator& evaluator) : evaluator_(evaluator) {}
  void arm(int at) {
    seen_ = 0;
    at_ = at;
  }
  int seen() const { return seen_; }
  void evaluation_state_changed(graph::NodeId, graph::NodeState) override {
    if (++seen_ == at_) evaluator_.cancel();
  }

 private:
  graph::Evaluator& evaluator_;
  std::atomic<int> seen_{0};
  std::atomic<int> at_{-1};
};

struct Outcome {
  std::vector<graph::Hash128> hashes;        // kValues, in order
  std::map<std::string, std::string> files;  // every exported file (relative path) -> bytes
};

class CancellationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    graph::Graph& g = *graph_;
    for (const std::string& name : kExports) {
      const std::string path = std::get<std::string>(g.param(g.id(name), "path"));
      g.set_param(g.id(name), "path", (exports_ / path).string());
    }
    for (const std::string& v : kValues) plugs_.push_back(g.plug(v));
    for (const std::string& e : kExports) plugs_.push_back(g.plug(e + ".path"));
  }

  // Evaluates every plug; fails the test unless all succeed.
  Outcome evaluate_all(graph::Evaluator& evaluator) {
    const std::vector<graph::EvalResult> results = evaluator.evaluate(plugs_);
    Outcome outcome;
    for (size_t i = 0; i < results.size(); ++i) {
      EXPECT_TRUE(results[i].ok()) << results[i].error;
      if (!results[i].ok()) return outcome;
      if (i < kValues.size()) outcome.hashes.push_back(results[i].value->hash());
    }
    for (const auto& entry : fs::recursive_directory_iterator(exports_.path()))
      if (entry.is_regular_file())
        outcome.files[fs::relative(entry.path(), exports_.path()).string()] =
            read_file(entry.path());
    return outcome;
  }

  testing::TempFolder exports_;
  std::unique_ptr<graph::Graph> graph_ =
      testing::load_sample_preset("supplemental_retarget.json", small_sample_root());
  std::unique_ptr<graph::Executor> executor_ = graph::make_thread_pool_executor(2);
  std::vector<graph::Plug> plugs_;
};

// An export's content as two equal runs agree on it: report.json without its wall-clock cook
// times (timings_ms), everything else byte for byte.
std::string comparable(const std::string& name, const std::string& bytes) {
  if (fs::path(name).filename() != "report.json") return bytes;
  nlohmann::json report = nlohmann::json::parse(bytes);
  report.erase("timings_ms");
  return report.dump();
}

TEST_F(CancellationTest, NextEvaluationAfterAnyCancelEqualsAnUninterruptedOne) {
  // The reference: one uninterrupted evaluation on its own cache.
  Outcome reference;
  double reference_seconds = 0.0;
  int reference_state_changes = 0;
  {
    graph::Cache cache;
    graph::Evaluator evaluator(*graph_, cache, *executor_);
    CancelAtStateChange counter(evaluator);
    graph_->add_observer(&counter);
    const Clock::time_point start = Clock::now();
    reference = evaluate_all(evaluator);
    reference_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    reference_state_changes = counter.seen();
    graph_->remove_observer(&counter);
  }
  ASSERT_EQ(reference.hashes.size(), kValues.size());
  ASSERT_GE(reference.files.size(), kExports.size());
  ASSERT_GT(reference_state_changes, 10);

  graph::Cache cache;
  graph::Evaluator evaluator(*graph_, cache, *executor_);
  CancelAtStateChange canceller(evaluator);
  graph_->add_observer(&canceller);
  std::mt19937 random(20110401);
  int cancelled = 0;
  const int rounds = cancellation_rounds();
  for (int i = 0; i < rounds; ++i) {
    SCOPED_TRACE("cancellation " + std::to_string(i));
    cache.clear();  // each round starts cold, so there is a long evaluation to interrupt
    fs::remove_all(exports_.path());
    fs::create_directories(exports_.path());
    std::vector<graph::EvalResult> interrupted;
    if (i % 2 == 0) {
      // A random delay within the uninterrupted evaluation's duration.
      canceller.arm(-1);
      std::thread run([&] { interrupted = evaluator.evaluate(plugs_); });
      std::uniform_real_distribution<double> delay(0.0, reference_seconds);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay(random)));
      evaluator.cancel();
      run.join();
    } else {
      // A random node state change, from whichever worker thread reports it.
      canceller.arm(std::uniform_int_distribution<int>(1, reference_state_changes)(random));
      interrupted = evaluator.evaluate(plugs_);
      canceller.arm(-1);
    }
    for (const graph::EvalResult& r : interrupted) {
      EXPECT_TRUE(r.ok() || r.cancelled) << r.error;
      if (r.cancelled) {
        ++cancelled;
        break;
      }
    }
    const Outcome next = evaluate_all(evaluator);
    ASSERT_EQ(next.hashes, reference.hashes);
    ASSERT_EQ(next.files.size(), reference.files.size());
    for (const auto& [name, bytes] : reference.files) {
      const auto it = next.files.find(name);
      ASSERT_NE(it, next.files.end()) << name;
      ASSERT_TRUE(comparable(name, it->second) == comparable(name, bytes))
          << name << " differs from the uninterrupted run's";
    }
  }
  graph_->remove_observer(&canceller);
  // Most rounds must really have been interrupted, or the test would prove nothing.
  EXPECT_GE(cancelled, rounds / 2);
  RecordProperty("cancelled", cancelled);
  RecordProperty("reference_seconds", std::to_string(reference_seconds));
}

}  // namespace
}  // namespace fg
