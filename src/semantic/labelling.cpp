// Facet's labelling solver: DFS + forward checking + branch and bound on the wildcard count.
#include "facet/semantic/labelling.hpp"

#include <algorithm>
#include <bit>
#include <limits>

namespace facet::semantic {

namespace {

LabelMask AllLabels(std::size_t count) { return count >= 64 ? ~LabelMask{0} : (LabelMask{1} << count) - 1; }

bool Better(const Labelling& a, const Labelling& b) {
  if (a.wildcard_points != b.wildcard_points) return a.wildcard_points < b.wildcard_points;
  return a.labels < b.labels;
}

class Search {
 public:
  Search(const ConstraintTables& t, const std::vector<PlaneObservation>& planes, bool has_wildcard,
         std::size_t wildcard_id, const LabellingConfig& config)
      : t_(t), planes_(planes), has_wildcard_(has_wildcard), wildcard_id_(wildcard_id), config_(config),
        assigned_(t.n, kUnassigned), domains_(t.n + 1, std::vector<LabelMask>(t.n)) {
    for (const PlaneObservation& p : planes)
      cost_.push_back(config.cost == WildcardCost::kPoints ? std::max<std::size_t>(p.points, 1) : 1);
  }

  void Run(LabellingResult& out) {
    domains_[0] = t_.unary;
    Dfs(0, 0);
    out.nodes = nodes_;
    out.equally_good = equally_good_;
    out.labellings = std::move(best_list_);
  }
  bool HitLimit() const { return limit_hit_; }

 private:
  static constexpr std::size_t kUnassigned = std::numeric_limits<std::size_t>::max();

  // `spent`: wildcard cost of the planes assigned so far.
  void Dfs(std::size_t depth, std::size_t spent) {
    if (limit_hit_) return;
    if (++nodes_ > config_.max_nodes) {
      limit_hit_ = true;
      return;
    }
    const std::vector<LabelMask>& dom = domains_[depth];
    std::size_t forced = 0, pick = kUnassigned;
    int pick_size = std::numeric_limits<int>::max();
    for (std::size_t j = 0; j < t_.n; ++j) {
      if (assigned_[j] != kUnassigned) continue;
      const int size = std::popcount(dom[j]);
      if (size == 0) forced += cost_[j];
      if (size < pick_size || (size == pick_size && planes_[j].points > planes_[pick].points)) {
        pick_size = size;
        pick = j;
      }
    }
    if (forced > 0 && !has_wildcard_) return;
    if (spent + forced > best_) return;  // bound: every empty domain will cost its wildcard
    if (pick == kUnassigned) {
      Record(spent);
      return;
    }
    for (LabelMask m = dom[pick]; m != 0; m &= m - 1) {
      const auto a = static_cast<std::size_t>(std::countr_zero(m));
      assigned_[pick] = a;
      std::vector<LabelMask>& next = domains_[depth + 1];
      const LabelMask* row = &t_.pair[(pick * t_.n) * t_.labels + a];
      for (std::size_t j = 0; j < t_.n; ++j)
        next[j] = assigned_[j] == kUnassigned ? dom[j] & row[j * t_.labels] : dom[j];
      Dfs(depth + 1, spent);
    }
    if (has_wildcard_) {
      assigned_[pick] = wildcard_id_;
      domains_[depth + 1] = dom;
      Dfs(depth + 1, spent + cost_[pick]);
    }
    assigned_[pick] = kUnassigned;
  }

  void Record(std::size_t cost) {
    if (cost < best_) {
      best_ = cost;
      best_list_.clear();
      equally_good_ = 0;
    }
    ++equally_good_;
    Labelling l;
    l.labels = assigned_;
    for (std::size_t i = 0; i < t_.n; ++i)
      if (assigned_[i] == wildcard_id_) {
        ++l.wildcards;
        l.wildcard_points += planes_[i].points;
      }
    const auto at = std::lower_bound(best_list_.begin(), best_list_.end(), l, Better);
    if (static_cast<std::size_t>(at - best_list_.begin()) >= config_.max_labellings) return;
    best_list_.insert(at, std::move(l));
    if (best_list_.size() > config_.max_labellings) best_list_.pop_back();
  }

  const ConstraintTables& t_;
  const std::vector<PlaneObservation>& planes_;
  bool has_wildcard_;
  std::size_t wildcard_id_;
  const LabellingConfig& config_;
  std::vector<std::size_t> assigned_;
  std::vector<std::size_t> cost_;  // wildcard cost per plane
  std::vector<std::vector<LabelMask>> domains_;  // per depth
  std::size_t nodes_ = 0, best_ = std::numeric_limits<std::size_t>::max(), equally_good_ = 0;
  bool limit_hit_ = false;
  std::vector<Labelling> best_list_;
};

}  // namespace

std::string ToString(LabellingStatus s) {
  switch (s) {
    case LabellingStatus::kOk: return "ok";
    case LabellingStatus::kAmbiguous: return "ambiguous";
    case LabellingStatus::kNoPlanes: return "no_planes";
    case LabellingStatus::kInconsistent: return "inconsistent";
    case LabellingStatus::kSearchLimit: return "search_limit";
    case LabellingStatus::kTooManyPlanes: return "too_many_planes";
  }
  return "?";
}

ConstraintTables BuildTables(const Knowledge& k, const CompiledRelations& rel) {
  ConstraintTables t;
  t.n = rel.plane_count;
  t.labels = k.LabelCount();
  const LabelMask all = AllLabels(t.labels);
  t.unary.assign(t.n, all);
  for (std::size_t i = 0; i < t.n; ++i)
    for (const std::optional<Relation>& r : rel.unary[i])
      if (r && k.Uses(*r)) t.unary[i] &= k.unary[static_cast<std::size_t>(*r)];
  t.pair.assign(t.n * t.n * t.labels, all);
  for (std::size_t i = 0; i < t.n; ++i)
    for (std::size_t j = 0; j < t.n; ++j) {
      if (i == j) continue;
      for (const Relation r : rel.Between(i, j)) {
        if (!k.Uses(r)) continue;
        const std::vector<LabelMask>& table = k.binary[static_cast<std::size_t>(r)];
        for (std::size_t a = 0; a < t.labels; ++a) t.pair[(i * t.n + j) * t.labels + a] &= table[a];
      }
    }
  return t;
}

LabellingResult SolveLabelling(const Knowledge& knowledge, const CompiledRelations& relations,
                               const std::vector<PlaneObservation>& planes, const LabellingConfig& config) {
  LabellingResult out;
  const std::size_t n = relations.plane_count;
  if (n == 0) {
    out.status = LabellingStatus::kNoPlanes;
    return out;
  }
  if (n > config.max_planes || planes.size() != n) {
    out.status = LabellingStatus::kTooManyPlanes;
    return out;
  }
  const ConstraintTables tables = BuildTables(knowledge, relations);
  Search search(tables, planes, !knowledge.wildcard.empty(), knowledge.WildcardId(), config);
  search.Run(out);
  if (search.HitLimit())
    out.status = LabellingStatus::kSearchLimit;
  else if (out.labellings.empty())
    out.status = LabellingStatus::kInconsistent;
  else
    out.status = out.equally_good > 1 ? LabellingStatus::kAmbiguous : LabellingStatus::kOk;
  return out;
}

LabellingResult LabelPlanes(const Knowledge& knowledge, const std::vector<PlaneObservation>& planes,
                            const RelationConfig& relation_config, const LabellingConfig& config) {
  if (planes.size() > config.max_planes) {
    LabellingResult out;
    out.status = LabellingStatus::kTooManyPlanes;
    return out;
  }
  return SolveLabelling(knowledge, CompileRelations(planes, relation_config), planes, config);
}

}  // namespace facet::semantic
