// Cooperative cancellation: a token shared by an evaluation and the nodes it runs. A child
// token is cancelled when its parent is (nested graph evaluations inherit the outer one's).
#pragma once

#include <atomic>
#include <memory>

namespace fg::graph {

class CancelToken {
 public:
  CancelToken() : state_(std::make_shared<State>()) {}

  void cancel() const { state_->cancelled.store(true, std::memory_order_relaxed); }
  bool cancelled() const {
    for (const State* s = state_.get(); s; s = s->parent.get())
      if (s->cancelled.load(std::memory_order_relaxed)) return true;
    return false;
  }
  CancelToken child() const {
    CancelToken token;
    token.state_->parent = state_;
    return token;
  }
  bool same_as(const CancelToken& other) const { return state_ == other.state_; }

 private:
  struct State {
    std::atomic<bool> cancelled{false};
    std::shared_ptr<const State> parent;
  };
  std::shared_ptr<State> state_;
};

}  // namespace fg::graph
