#include "core/exclusive_lsq.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace fg {

std::vector<int> violated_groups(const Eigen::VectorXd& w,
                                 const std::vector<std::vector<int>>& groups) {
  std::vector<int> out;
  for (size_t g = 0; g < groups.size(); ++g) {
    int above = 0;
    for (int k : groups[g]) above += w[k] > 0.0;
    if (above >= 2) out.push_back(static_cast<int>(g));
  }
  return out;
}

namespace {

struct Search {
  Search(const BoundedLsqSolver& solver_, const Eigen::VectorXd& bt_d_, double d_squared_norm_,
         const std::vector<std::vector<int>>& groups_, const Eigen::VectorXd* prior_,
         const ExclusiveOptions& options_, Eigen::VectorXd lower_, const BoundedLsqState& start_)
      : solver(solver_),
        bt_d(bt_d_),
        d_squared_norm(d_squared_norm_),
        groups(groups_),
        prior(prior_),
        options(options_),
        lower(std::move(lower_)),
        start(start_),
        states(static_cast<size_t>(std::max(options_.max_branch_depth, 0)) + 1) {}

  const BoundedLsqSolver& solver;
  const Eigen::VectorXd& bt_d;
  double d_squared_norm;
  const std::vector<std::vector<int>>& groups;
  const Eigen::VectorXd* prior;
  const ExclusiveOptions& options;
  Eigen::VectorXd lower;
  // With a temporal term every relaxation starts from the incoming state: its weights are the
  // previous frame's, which the term pulls towards. Without one a child starts from its parent's
  // solution, a few active-set changes away (the minimiser is the same: H ≻ 0 or, rank
  // deficient, another one of equal objective).
  const BoundedLsqState& start;
  // One state per depth, reused by every node at that depth (copies into held storage).
  std::vector<BoundedLsqState> states;

  ExclusiveResult out;
  BoundedLsqState best_state;
  bool found = false;

  // A relaxation warm-started from `from` (the parent's state; null: the incoming state).
  BoundedLsqResult relax(BoundedLsqState& state, const Eigen::VectorXd& upper,
                         const BoundedLsqState* from) {
    ++out.relaxations;
    const bool temporal = solver.options().temporal > 0.0;
    if (temporal || from == nullptr) {
      state = start;
    } else if (from != &state) {
      state = *from;
    }
    return solver.solve_projected_within(bt_d, d_squared_norm, state, prior, &lower, &upper);
  }

  void offer(const BoundedLsqResult& r, const BoundedLsqState& state, bool proven) {
    if (!proven) out.proven_optimal = false;
    if (!found || r.objective < out.result.objective) {
      out.result = r;
      best_state = state;
      found = true;
    }
  }

  // Children of a node that violates group g: member m kept, the others held at ≤ 0.
  std::vector<Eigen::VectorXd> branches(const Eigen::VectorXd& upper, const Eigen::VectorXd& w,
                                        int g) const {
    std::vector<int> members = groups[static_cast<size_t>(g)];
    // Largest weight first: a good incumbent early prunes the rest.
    std::stable_sort(members.begin(), members.end(), [&](int a, int b) { return w[a] > w[b]; });
    std::vector<Eigen::VectorXd> out_branches;
    for (int keep : members) {
      Eigen::VectorXd child = upper;
      bool possible = true;
      for (int k : groups[static_cast<size_t>(g)]) {
        if (k == keep) continue;
        if (lower[k] > 0.0) possible = false;
        child[k] = std::min(child[k], 0.0);
      }
      if (possible) out_branches.push_back(std::move(child));
    }
    return out_branches;
  }

  // A node: its relaxation warm-started from `from` (null: its parent's state; at the root, the
  // incoming one), then its children.
  void visit(const Eigen::VectorXd& upper, int depth, const BoundedLsqState* from = nullptr) {
    BoundedLsqState& state = states[static_cast<size_t>(depth)];
    if (!from && depth > 0) from = &states[static_cast<size_t>(depth) - 1];
    const BoundedLsqResult r = relax(state, upper, from);
    if (depth == 0) out.relaxed_objective = r.objective;
    if (found && r.objective >= out.result.objective) return;  // pruned: cannot do better
    const std::vector<int> violated = violated_groups(r.w, groups);
    if (violated.empty()) {
      offer(r, state, true);
      return;
    }
    if (depth >= options.max_branch_depth) {
      greedy(state, upper, r);
      return;
    }
    if (depth == 0 && solver.inverse_gram().size() != 0 &&
        static_cast<int>(violated.size()) <= options.max_branch_depth) {
      visit_leaves(upper, r, violated);
      return;
    }
    // Branch on the violated group whose runner-up weight is largest (the most contested).
    int pick = violated.front();
    double contested = -1;
    for (int g : violated) {
      std::vector<double> ws;
      for (int k : groups[static_cast<size_t>(g)]) ws.push_back(r.w[k]);
      std::sort(ws.rbegin(), ws.rend());
      if (ws[1] > contested) contested = ws[1], pick = g;
    }
    const std::vector<Eigen::VectorXd> children = branches(upper, r.w, pick);
    if (children.empty())
      throw InputError("exclusive group " + std::to_string(pick) +
                       ": more than one member has a lower bound above 0");
    for (const Eigen::VectorXd& child : children) {
      // Skipped unsolved when even the bound on what holding its members at 0 costs reaches the
      // incumbent (less 1e-9 of it: a margin for its rounding, far below any real difference).
      if (found &&
          r.objective + (1 - 1e-9) * holding_cost(child, r.w, pick) >= out.result.objective)
        continue;
      visit(child, depth + 1);
    }
  }

  // The root's violated groups branched all at once: a leaf keeps one member of each (the others
  // held at ≤ 0), and every exclusive solution lies in some leaf. Holding the set S costs at
  // least ½·w_Sᵀ((H₀⁻¹)_SS)⁻¹w_S over the root (BoundedLsqSolver::inverse_gram), a bound on all
  // of S at once where the depth-first search bounds one group at a time: leaves are solved in
  // order of it, and once it reaches the incumbent the rest are pruned unsolved. A leaf that
  // violates groups the root did not goes on depth first below it.
  void visit_leaves(const Eigen::VectorXd& upper, const BoundedLsqResult& root,
                    const std::vector<int>& violated) {
    struct Leaf {
      Eigen::VectorXd upper;
      double bound;
    };
    std::vector<Leaf> leaves{{upper, 0.0}};
    for (int g : violated) {
      std::vector<Leaf> next;
      for (const Leaf& leaf : leaves)
        for (Eigen::VectorXd& child : branches(leaf.upper, root.w, g))
          next.push_back({std::move(child), 0.0});
      if (next.empty())
        throw InputError("exclusive group " + std::to_string(g) +
                         ": more than one member has a lower bound above 0");
      leaves = std::move(next);
    }
    for (Leaf& leaf : leaves) leaf.bound = holding_bound(leaf.upper, upper, root.w);
    std::stable_sort(leaves.begin(), leaves.end(),
                     [](const Leaf& a, const Leaf& b) { return a.bound < b.bound; });
    const int depth = static_cast<int>(violated.size());
    for (const Leaf& leaf : leaves) {
      if (found && root.objective + (1 - 1e-9) * leaf.bound >= out.result.objective) break;
      visit(leaf.upper, depth, &states[0]);
    }
  }

  // ½·w_Sᵀ((H₀⁻¹)_SS)⁻¹w_S for S the weights `held` holds at ≤ 0 that `upper` does not.
  double holding_bound(const Eigen::VectorXd& held, const Eigen::VectorXd& upper,
                       const Eigen::VectorXd& w) const {
    std::vector<Eigen::Index> S;
    for (Eigen::Index k = 0; k < held.size(); ++k)
      if (held[k] <= 0.0 && upper[k] > 0.0) S.push_back(k);
    const Eigen::MatrixXd& inverse = solver.inverse_gram();
    const Eigen::Index n = static_cast<Eigen::Index>(S.size());
    Eigen::MatrixXd M(n, n);
    Eigen::VectorXd wS(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      wS[i] = w[S[static_cast<size_t>(i)]];
      for (Eigen::Index j = 0; j < n; ++j)
        M(i, j) = inverse(S[static_cast<size_t>(i)], S[static_cast<size_t>(j)]);
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    if (llt.info() != Eigen::Success) return 0.0;  // no bound: the leaf is solved
    return std::max(0.0, 0.5 * wS.dot(llt.solve(wS)));
  }

  // A lower bound on the objective increase from r's solution w to the child holding members
  // of group g at ≤ 0 (BoundedLsqSolver::inverse_gram_diagonal): the largest over held members.
  double holding_cost(const Eigen::VectorXd& child, const Eigen::VectorXd& w, int g) const {
    const Eigen::VectorXd& inverse = solver.inverse_gram_diagonal();
    double cost = 0.0;
    for (int k : groups[static_cast<size_t>(g)])
      if (child[k] <= 0.0 && w[k] > 0.0) cost = std::max(cost, 0.5 * w[k] * w[k] / inverse[k]);
    return cost;
  }

  // Beyond depth k: keep each violated group's largest weight until none is violated.
  void greedy(BoundedLsqState& state, Eigen::VectorXd upper, BoundedLsqResult r) {
    for (size_t round = 0; round <= groups.size(); ++round) {
      const std::vector<int> violated = violated_groups(r.w, groups);
      if (violated.empty()) {
        offer(r, state, false);
        return;
      }
      for (int g : violated) {
        const std::vector<Eigen::VectorXd> children = branches(upper, r.w, g);
        if (children.empty())
          throw InputError("exclusive group " + std::to_string(g) +
                           ": more than one member has a lower bound above 0");
        upper = children.front();
      }
      r = relax(state, upper, &state);
    }
  }
};

}  // namespace

ExclusiveResult solve_exclusive_frame(const BoundedLsqSolver& solver, const Eigen::VectorXd& bt_d,
                                      double d_squared_norm,
                                      const std::vector<std::vector<int>>& groups,
                                      BoundedLsqState& state, const Eigen::VectorXd* prior,
                                      const ExclusiveOptions& options, const Eigen::VectorXd* lower,
                                      const Eigen::VectorXd* upper) {
  const int K = solver.num_variables();
  for (const auto& group : groups)
    for (int k : group)
      if (k < 0 || k >= K)
        throw InputError("exclusive group: variable " + std::to_string(k) + " is out of range (" +
                         std::to_string(K) + " variables)");
  const BoundedLsqState start = state;
  Search search(solver, bt_d, d_squared_norm, groups, prior, options,
                lower ? *lower : solver.lower(), start);
  search.visit(upper ? *upper : solver.upper(), 0);
  ExclusiveResult out = std::move(search.out);
  if (!out.proven_optimal) {
    const double f = out.result.objective;
    out.gap_bound = (f - out.relaxed_objective) / std::max(std::abs(f), 1e-300);
  }
  state = std::move(search.best_state);
  return out;
}

}  // namespace fg
