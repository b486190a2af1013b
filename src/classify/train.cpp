// Training of seed 002 §3.2.2: features of labelled points, one EM mixture per class and scale.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "facet/classify/classifier.hpp"
#include "facet/classify/label_map.hpp"

namespace facet::classify {
namespace {

/// The first `n` of a seeded Fisher–Yates shuffle of `items` (all of them when n >= size).
template <typename T>
void KeepRandom(std::vector<T>& items, std::size_t n, std::mt19937_64& rng) {
  if (items.size() <= n) return;
  for (std::size_t i = 0; i < n; ++i) {
    std::uniform_int_distribution<std::size_t> pick(i, items.size() - 1);
    std::swap(items[i], items[pick(rng)]);
  }
  items.resize(n);
}

struct Sample {
  std::uint32_t class_id;
  std::vector<Eigen::Vector3d> features;  ///< one per classifier
  std::vector<bool> valid;                ///< one per classifier: the neighbourhood has eigenvalues
};

/// Mean and standard deviation per feature dimension over the valid samples of one scale.
void Standardisation(const std::vector<Sample>& samples, std::size_t scale, ScaleClassifier& c) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (const Sample& s : samples) {
    if (!s.valid[scale]) continue;
    sum += s.features[scale];
    sum_sq += s.features[scale].cwiseAbs2();
    ++count;
  }
  const double n = static_cast<double>(std::max<std::size_t>(count, 1));
  c.feature_mean = sum / n;
  const Eigen::Vector3d var = (sum_sq / n - c.feature_mean.cwiseAbs2()).cwiseMax(0.0);
  for (int d = 0; d < 3; ++d) c.feature_scale(d) = var(d) > 1e-30 ? std::sqrt(var(d)) : 1.0;
}

}  // namespace

void Validate(const TrainConfig& c) {
  Validate(c.spec);
  Validate(c.em);
  if (c.max_queries_per_cloud < 1)
    throw std::invalid_argument("TrainConfig.max_queries_per_cloud: must be >= 1");
  if (c.max_samples_per_class < 1)
    throw std::invalid_argument("TrainConfig.max_samples_per_class: must be >= 1");
}

TrainResult TrainClassifier(const std::vector<LabelledCloud>& clouds, const TrainConfig& config) {
  Validate(config);
  std::mt19937_64 rng(config.seed);
  TrainResult result;
  std::vector<Sample> by_class[kClassCount + 1];
  std::size_t labelled[kClassCount + 1] = {0, 0, 0, 0};
  for (const LabelledCloud& lc : clouds) {
    if (lc.cloud == nullptr || lc.classes.size() != lc.cloud->size())
      throw std::invalid_argument("TrainClassifier: class vector does not match its cloud");
    // Sampled per class so that rare classes (wires, poles) get samples; priors count everything.
    std::vector<std::size_t> queries, of_class[kClassCount + 1];
    for (std::size_t i = 0; i < lc.classes.size(); ++i)
      if (lc.classes[i] >= 1 && lc.classes[i] <= kClassCount && lc.cloud->IsValid(i))
        of_class[lc.classes[i]].push_back(i);
    for (std::uint32_t c = 1; c <= kClassCount; ++c) {
      labelled[c] += of_class[c].size();
      KeepRandom(of_class[c], config.max_queries_per_cloud, rng);
      queries.insert(queries.end(), of_class[c].begin(), of_class[c].end());
    }
    std::sort(queries.begin(), queries.end());  // tree locality
    const auto scales = ComputeScales(*lc.cloud, queries, config.spec);
    const std::size_t first = scales.size() - ClassifierCount(config.spec);  // kAdaptiveGrid: skip r*
    for (std::size_t q = 0; q < queries.size(); ++q) {
      Sample s{lc.classes[queries[q]], {}, {}};
      bool any = false;
      for (std::size_t k = first; k < scales.size(); ++k) {
        s.valid.push_back(HasEigenvalues(scales[k].points[q].status));
        any = any || s.valid.back();
        s.features.push_back(SaliencyFeatures(scales[k].points[q].eigenvalues, config.spec.normalization));
      }
      if (!any) {
        ++result.degenerate;
        continue;
      }
      ++result.samples[s.class_id];
      by_class[s.class_id].push_back(std::move(s));
    }
  }
  std::vector<Sample> all;
  for (std::uint32_t c = 1; c <= kClassCount; ++c) {
    KeepRandom(by_class[c], config.max_samples_per_class, rng);
    all.insert(all.end(), by_class[c].begin(), by_class[c].end());
  }
  if (all.empty()) throw std::invalid_argument("TrainClassifier: no labelled point with features");
  const std::size_t total = labelled[1] + labelled[2] + labelled[3];
  ClassifierModel& model = result.model;
  model.spec = config.spec;
  const std::size_t n_scales = ClassifierCount(config.spec);
  const bool radii = UsesRadii(config.spec.method);
  for (std::size_t sc = 0; sc < n_scales; ++sc) {
    ScaleClassifier classifier;
    if (config.spec.method == ScaleMethod::kFixed) classifier.radius_m = config.spec.fixed.radius_m;
    if (radii) classifier.radius_m = config.spec.multi_radii_m[sc];
    Standardisation(all, sc, classifier);
    for (std::uint32_t c = 1; c <= kClassCount; ++c) {
      std::vector<Eigen::Vector3d> z;
      for (const Sample& s : by_class[c])
        if (s.valid[sc])
          z.push_back((s.features[sc] - classifier.feature_mean).cwiseQuotient(classifier.feature_scale));
      const EmResult em = TrainMixture(z, config.em);
      if (em.status != EmStatus::kOk) {
        if (sc == 0) result.missing_classes.push_back(c);
        continue;
      }
      ClassModel m;
      m.class_id = c;
      m.prior = config.uniform_priors ? 1.0 / kClassCount
                                      : static_cast<double>(labelled[c]) / static_cast<double>(total);
      m.samples = z.size();
      m.mixture = em.mixture;
      classifier.classes.push_back(std::move(m));
    }
    if (classifier.classes.empty())
      throw std::invalid_argument("TrainClassifier: no class has enough samples");
    model.scales.push_back(std::move(classifier));
  }
  return result;
}

}  // namespace facet::classify
