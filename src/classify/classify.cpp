// Classification of seed 002 §3.2.2: class likelihoods of eq. 22, the posterior maximiser of eq. 23.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "facet/classify/classifier.hpp"
#include "facet/classify/label_map.hpp"

namespace facet::classify {

namespace {

constexpr std::size_t kAll = static_cast<std::size_t>(-1);

/// §4.4: the classifier whose radius is nearest to the point's adaptive support radius r*
/// (scales[0]), among those whose neighbourhood has features; kAll when r* is undefined.
std::size_t NearestRadius(const ClassifierModel& model, const std::vector<ScaleSelectionResult>& scales,
                          std::size_t i) {
  const PointScale& adaptive = scales[0].points[i];
  if (!HasEigenvalues(adaptive.status)) return kAll;
  std::size_t best = kAll;
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < model.scales.size(); ++s) {
    const double gap = std::abs(model.scales[s].radius_m - adaptive.radius_m);
    if (HasEigenvalues(scales[s + 1].points[i].status) && gap < best_gap) {
      best_gap = gap;
      best = s;
    }
  }
  return best == kAll ? kAll - 1 : best;  // none usable: classify nothing
}

/// The class of the largest log joint among `n` and its posterior (softmax); none when all are -inf.
PointClass MostProbable(const double* log_joint, const std::uint32_t* class_ids, std::size_t n) {
  double best = -std::numeric_limits<double>::infinity();
  std::uint32_t best_class = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (log_joint[i] > best) {
      best = log_joint[i];
      best_class = class_ids[i];
    }
  if (!std::isfinite(best)) return {};
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += std::exp(log_joint[i] - best);
  return {best_class, static_cast<float>(1.0 / sum)};  // P(C_best | f)
}

const ClassModel* FindClass(const ScaleClassifier& classifier, std::uint32_t class_id) {
  for (const ClassModel& c : classifier.classes)
    if (c.class_id == class_id) return &c;
  return nullptr;
}

}  // namespace

PointClass ClassifyFeature(const ScaleClassifier& classifier, const Eigen::Vector3d& feature) {
  const Eigen::Vector3d z = (feature - classifier.feature_mean).cwiseQuotient(classifier.feature_scale);
  double log_joint[8];
  std::uint32_t ids[8];
  const std::size_t n = std::min<std::size_t>(classifier.classes.size(), 8);
  for (std::size_t i = 0; i < n; ++i) {
    const ClassModel& c = classifier.classes[i];
    log_joint[i] = std::log(c.prior) + c.mixture.LogLikelihood(z);  // log P(C_i) p(f | C_i)
    ids[i] = c.class_id;
  }
  return MostProbable(log_joint, ids, n);
}

PointClass ClassifyFeaturesJointly(const std::vector<ScaleClassifier>& classifiers,
                                   const std::vector<std::optional<Eigen::Vector3d>>& features) {
  if (features.size() != classifiers.size())
    throw std::invalid_argument("ClassifyFeaturesJointly: one feature per classifier expected");
  double log_joint[kClassCount];
  std::uint32_t ids[kClassCount];
  bool any_scale = false;
  for (std::uint32_t c = 1; c <= kClassCount; ++c) {
    double sum = 0.0, prior = 0.0;
    for (std::size_t s = 0; s < classifiers.size(); ++s) {
      if (!features[s]) continue;
      any_scale = true;
      const ScaleClassifier& sc = classifiers[s];
      const ClassModel* m = FindClass(sc, c);
      if (m == nullptr) {
        prior = 0.0;  // no mixture for this class at a scale that has a feature: left out
        break;
      }
      sum += m->mixture.LogLikelihood((*features[s] - sc.feature_mean).cwiseQuotient(sc.feature_scale));
      prior = m->prior;
    }
    ids[c - 1] = c;
    log_joint[c - 1] = prior > 0 ? std::log(prior) + sum : -std::numeric_limits<double>::infinity();
  }
  return any_scale ? MostProbable(log_joint, ids, kClassCount) : PointClass{};
}

ClassificationResult ClassifyCloud(const PointCloud& cloud, const ClassifierModel& model,
                                   const std::vector<std::size_t>& queries) {
  if (model.scales.empty()) throw std::invalid_argument("ClassifyCloud: the model has no classifier");
  std::vector<std::size_t> all;
  if (queries.empty()) {
    all.resize(cloud.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  }
  const std::vector<std::size_t>& q = queries.empty() ? all : queries;
  const auto scales = ComputeScales(cloud, q, model.spec);
  const std::size_t first = scales.size() - ClassifierCount(model.spec);  // kAdaptiveGrid: r* first
  if (ClassifierCount(model.spec) != model.scales.size())
    throw std::invalid_argument("ClassifyCloud: the model has " + std::to_string(model.scales.size()) +
                                " classifiers but its feature spec needs " +
                                std::to_string(ClassifierCount(model.spec)));
  ClassificationResult r;
  r.classes.assign(q.size(), 0);
  r.confidence.assign(q.size(), 0.0f);
  r.scales = scales.front().points;
  std::vector<std::optional<Eigen::Vector3d>> joint_features(model.scales.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    PointClass best;
    if (model.spec.method == ScaleMethod::kMultiJoint) {
      for (std::size_t s = 0; s < model.scales.size(); ++s) {
        const PointScale& ps = scales[first + s].points[i];
        joint_features[s].reset();
        if (HasEigenvalues(ps.status))
          joint_features[s] = SaliencyFeatures(ps.eigenvalues, model.spec.normalization);
      }
      best = ClassifyFeaturesJointly(model.scales, joint_features);
    } else {
      // §4.5: with several scales, the most confident classifier decides.
      const std::size_t pick = first == 1 ? NearestRadius(model, scales, i) : kAll;
      for (std::size_t s = 0; s < model.scales.size(); ++s) {
        const PointScale& ps = scales[first + s].points[i];
        if (!HasEigenvalues(ps.status) || (pick != kAll && s != pick)) continue;
        const PointClass pc =
            ClassifyFeature(model.scales[s], SaliencyFeatures(ps.eigenvalues, model.spec.normalization));
        if (pc.class_id != 0 && pc.confidence > best.confidence) best = pc;
      }
    }
    r.classes[i] = best.class_id;
    r.confidence[i] = best.confidence;
    ++r.counts[best.class_id];
  }
  return r;
}

}  // namespace facet::classify
