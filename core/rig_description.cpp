#include "core/rig_description.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace fg {
namespace {

std::string lower_first(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

// Index of the shape spelled `name` up to the case of its first letter (ARKit exports differ:
// "eyeBlinkLeft", "EyeBlinkLeft"), or -1.
int find_spelling(const std::vector<std::string>& names, const std::string& name) {
  for (size_t k = 0; k < names.size(); ++k)
    if (lower_first(names[k]) == lower_first(name)) return static_cast<int>(k);
  return -1;
}

int find_exact(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// The other side of a left/right name ("browDown_L" → "browDown_R", "eyeBlinkLeft" →
// "eyeBlinkRight"), or "" when `name` names no left side.
std::string right_of_left(const std::string& name) {
  auto ends = [&](const std::string& s) {
    return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_L")) return name.substr(0, name.size() - 2) + "_R";
  if (ends("Left")) return name.substr(0, name.size() - 4) + "Right";
  return "";
}

// The default exclusive pairs: {base names, with "#" where the side goes}.
// clang-format off
const std::vector<std::pair<std::string, std::string>> kDefaultExclusive = {
    {"eyeBlink#", "eyeWide#"},
    {"mouthSmile#", "mouthFrown#"},
    {"jawLeft", "jawRight"},
    {"mouthLeft", "mouthRight"},
};
// clang-format on

// The spellings of a default name: ICT "_L"/"_R" and ARKit "Left"/"Right" for sided names.
std::vector<std::string> spellings(const std::string& pattern, bool left) {
  const size_t at = pattern.find('#');
  if (at == std::string::npos) return {pattern};
  const std::string stem = pattern.substr(0, at);
  return {stem + (left ? "_L" : "_R"), stem + (left ? "Left" : "Right")};
}

int find_any_spelling(const std::vector<std::string>& names,
                      const std::vector<std::string>& candidates) {
  for (const std::string& c : candidates)
    if (const int k = find_spelling(names, c); k >= 0) return k;
  return -1;
}

}  // namespace

bool ShapeRelations::default_limits() const {
  for (int k = 0; k < size(); ++k)
    if (lower[k] != 0.0 || upper[k] != 1.0 || multiplier[k] != 1.0 || offset[k] != 0.0 ||
        !active[static_cast<size_t>(k)])
      return false;
  return true;
}

RigDescription default_rig_description(const std::vector<std::string>& names) {
  RigDescription d;
  d.default_relations = false;
  for (const auto& [a, b] : kDefaultExclusive) {
    for (bool left : {true, false}) {
      if (a.find('#') == std::string::npos && !left) continue;  // unsided: once
      const int i = find_any_spelling(names, spellings(a, left));
      const int j = find_any_spelling(names, spellings(b, left));
      if (i >= 0 && j >= 0)
        d.exclusive.push_back({names[static_cast<size_t>(i)], names[static_cast<size_t>(j)]});
    }
  }
  for (const std::string& name : names) {
    const std::string right = right_of_left(name);
    if (right.empty()) continue;
    const int j = find_exact(names, right);
    if (j < 0) continue;
    // Mirror shapes that exclude each other (jawLeft, jawRight) are no symmetry pair.
    const std::vector<std::string> pair = {name, names[static_cast<size_t>(j)]};
    if (std::find(d.exclusive.begin(), d.exclusive.end(), pair) == d.exclusive.end())
      d.symmetry.push_back({pair[0], pair[1], 1.0});
  }
  return d;
}

ShapeRelations resolve_shape_relations(const RigDescription& d,
                                       const std::vector<std::string>& names) {
  const Eigen::Index K = static_cast<Eigen::Index>(names.size());
  ShapeRelations r;
  r.lower = Eigen::VectorXd::Zero(K);
  r.upper = Eigen::VectorXd::Ones(K);
  r.multiplier = Eigen::VectorXd::Ones(K);
  r.offset = Eigen::VectorXd::Zero(K);
  r.active.assign(static_cast<size_t>(K), 1);
  for (const auto& [name, l] : d.shapes) {
    const int k = find_exact(names, name);
    if (k < 0) continue;
    r.lower[k] = l.min;
    r.upper[k] = l.max;
    r.multiplier[k] = l.multiplier;
    r.offset[k] = l.offset;
  }
  for (const std::string& name : d.inactive)
    if (const int k = find_exact(names, name); k >= 0) r.active[static_cast<size_t>(k)] = 0;

  // Explicit relations first; a default one joins unless it repeats an explicit one.
  std::set<std::vector<int>> groups;
  auto add_group = [&](const std::vector<std::string>& group) {
    std::vector<int> ids;
    for (const std::string& name : group)
      if (const int k = find_exact(names, name); k >= 0) ids.push_back(k);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids.size() >= 2 && groups.insert(ids).second) r.exclusive.push_back(ids);
  };
  std::set<std::pair<int, int>> pairs;
  auto add_pair = [&](const SymmetryPair& s) {
    const int a = find_exact(names, s.left), b = find_exact(names, s.right);
    if (a < 0 || b < 0 || a == b) return;
    if (pairs.insert({std::min(a, b), std::max(a, b)}).second)
      r.symmetry.push_back({a, b, s.weight});
  };
  for (const auto& g : d.exclusive) add_group(g);
  for (const SymmetryPair& s : d.symmetry) add_pair(s);
  if (d.default_relations) {
    const RigDescription defaults = default_rig_description(names);
    for (const auto& g : defaults.exclusive) add_group(g);
    for (const SymmetryPair& s : defaults.symmetry) add_pair(s);
  }
  return r;
}

}  // namespace fg
