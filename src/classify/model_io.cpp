#include "facet/classify/model_io.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "detail/lines.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/io/atomic_file.hpp"

namespace facet::classify {
namespace {

constexpr const char* kMagic = "facet-classify-model";

/// Reads the lines of a model in order; every error names the file and line.
class Reader {
 public:
  Reader(std::string_view text, std::string name)
      : lines_(detail::TokenLines(text)), name_(std::move(name)) {}

  /// The next line, which must start with `keyword` and have `values` numbers after it (any
  /// count when values < 0).
  const detail::Line& Next(const char* keyword, int values) {
    if (pos_ >= lines_.size()) {
      std::ostringstream m;
      m << "ends before the '" << keyword << "' line";
      throw FormatError::InFile(name_, m.str());
    }
    const detail::Line& l = lines_[pos_++];
    line_ = l.number;
    std::ostringstream m;
    if (l.tokens[0] != keyword) {
      m << "expected '" << keyword << "', found '" << l.tokens[0] << "'";
      Fail(m.str());
    }
    if (values >= 0 && l.tokens.size() != static_cast<std::size_t>(values) + 1) {
      m << "'" << keyword << "' needs " << values << " values, found " << l.tokens.size() - 1;
      Fail(m.str());
    }
    current_ = &l;
    return l;
  }
  double Number(std::size_t i) const {
    if (i >= current_->tokens.size()) Fail("missing value");
    return detail::ParseToken<double>(current_->tokens[i], name_, line_, "value");
  }
  std::uint32_t Count(std::size_t i, std::uint32_t max) const {
    const auto v = detail::ParseToken<std::uint32_t>(current_->tokens.at(i), name_, line_, "count");
    if (v > max) Fail("count " + std::to_string(v) + " exceeds " + std::to_string(max));
    return v;
  }
  std::string Word(std::size_t i) const { return std::string(current_->tokens.at(i)); }
  bool AtEnd() const { return pos_ >= lines_.size(); }
  /// True when the next line starts with `keyword`.
  bool NextIs(const char* keyword) const { return pos_ < lines_.size() && lines_[pos_].tokens[0] == keyword; }
  [[noreturn]] void Fail(const std::string& message) const {
    throw FormatError::AtLine(name_, line_, message);
  }
  const std::string& name() const { return name_; }

 private:
  std::vector<detail::Line> lines_;
  std::string name_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
  const detail::Line* current_ = nullptr;
};

void ReadHeader(Reader& in) {
  const detail::Line& l = in.Next(kMagic, -1);
  (void)l;
  if (l.tokens.size() != 2) in.Fail("expected 'facet-classify-model VERSION'");
  const auto version = detail::ParseToken<int>(l.tokens[1], in.name(), l.number, "version");
  if (version != kModelVersion)
    in.Fail("model version " + std::to_string(version) + " is not supported (this build reads version " +
            std::to_string(kModelVersion) + ")");
}

FeatureSpec ReadSpec(Reader& in) {
  FeatureSpec s;
  in.Next("method", 1);
  try {
    s.method = ParseScaleMethod(in.Word(1));
    in.Next("normalization", 1);
    s.normalization = ParseFeatureNormalization(in.Word(1));
  } catch (const std::invalid_argument& e) {
    in.Fail(e.what());
  }
  in.Next("selection", 9);
  ScaleSelectionConfig& c = s.selection;
  c.d1 = in.Number(1);
  c.d2 = in.Number(2);
  c.k0 = in.Count(3, 100000);
  c.epsilon = in.Number(4);
  c.k_threshold = in.Count(5, 100000);
  c.max_count = in.Count(6, 100000);
  c.gamma = in.Number(7);
  c.k_min = in.Count(8, 100000);
  c.assumed_range_m = in.Number(9);
  in.Next("noise", 4);
  c.noise = {in.Number(1), in.Number(2), in.Number(3), in.Number(4)};
  in.Next("fixed", 3);
  s.fixed = {in.Number(1), in.Count(2, 10000000), in.Count(3, 100000)};
  const detail::Line& radii = in.Next("multi_radii", -1);
  s.multi_radii_m.clear();
  for (std::size_t i = 1; i < radii.tokens.size(); ++i) s.multi_radii_m.push_back(in.Number(i));
  s.neighborhoods = NeighborhoodMode::kExact;  // the first models have no such line: exact searches
  if (in.NextIs("neighborhoods")) {
    in.Next("neighborhoods", 5);
    try {
      s.neighborhoods = ParseNeighborhoodMode(in.Word(1));
    } catch (const std::invalid_argument& e) {
      in.Fail(e.what());
    }
    s.grid = {in.Number(2), in.Number(3), in.Number(4), static_cast<int>(in.Count(5, 1000))};
  }
  try {
    Validate(s);
  } catch (const std::invalid_argument& e) {
    in.Fail(std::string("invalid setting: ") + e.what());
  }
  return s;
}

ClassModel ReadClass(Reader& in) {
  ClassModel c;
  in.Next("class", 4);
  c.class_id = in.Count(1, kClassCount);
  if (c.class_id == 0) in.Fail("class id 0 is not a class");
  c.prior = in.Number(2);
  if (!(c.prior > 0 && c.prior <= 1)) in.Fail("prior " + std::to_string(c.prior) + " not in (0, 1]");
  c.samples = in.Count(3, 0xffffffffu);
  const std::uint32_t m = in.Count(4, 32);
  for (std::uint32_t j = 0; j < m; ++j) {
    in.Next("component", 10);
    c.mixture.weights.push_back(in.Number(1));
    c.mixture.means.emplace_back(in.Number(2), in.Number(3), in.Number(4));
    Eigen::Matrix3d cov;
    cov << in.Number(5), in.Number(6), in.Number(7), in.Number(6), in.Number(8), in.Number(9), in.Number(7),
        in.Number(9), in.Number(10);
    c.mixture.covariances.push_back(cov);
  }
  try {
    c.mixture.Check();
  } catch (const std::invalid_argument& e) {
    in.Fail("class " + std::to_string(c.class_id) + ": " + e.what());
  }
  return c;
}

}  // namespace

std::string FormatModel(const ClassifierModel& model) {
  std::ostringstream o;
  o << std::setprecision(17);
  const FeatureSpec& s = model.spec;
  const ScaleSelectionConfig& c = s.selection;
  o << kMagic << ' ' << kModelVersion << "\nmethod " << ToString(s.method) << "\nnormalization "
    << ToString(s.normalization) << "\n# d1 d2 k0 epsilon k_threshold max_count gamma k_min assumed_range_m\n"
    << "selection " << c.d1 << ' ' << c.d2 << ' ' << c.k0 << ' ' << c.epsilon << ' ' << c.k_threshold << ' '
    << c.max_count << ' ' << c.gamma << ' ' << c.k_min << ' ' << c.assumed_range_m << "\nnoise "
    << c.noise.sigma_near_m << ' ' << c.noise.range_near_m << ' ' << c.noise.sigma_far_m << ' '
    << c.noise.range_far_m << "\nfixed " << s.fixed.radius_m << ' ' << s.fixed.max_neighbors << ' '
    << s.fixed.k_min << "\nmulti_radii";
  for (double r : s.multi_radii_m) o << ' ' << r;
  o << "\n# neighborhoods share_cell_m min_radius_m max_radius_m cells_per_side\nneighborhoods "
    << ToString(s.neighborhoods) << ' ' << s.grid.share_cell_m << ' ' << s.grid.min_radius_m << ' '
    << s.grid.max_radius_m << ' ' << s.grid.cells_per_side;
  o << "\nscales " << model.scales.size() << '\n';
  for (const ScaleClassifier& sc : model.scales) {
    o << "# radius mean[3] scale[3] classes\nscale " << sc.radius_m;
    for (int d = 0; d < 3; ++d) o << ' ' << sc.feature_mean(d);
    for (int d = 0; d < 3; ++d) o << ' ' << sc.feature_scale(d);
    o << ' ' << sc.classes.size() << '\n';
    for (const ClassModel& cm : sc.classes) {
      o << "class " << cm.class_id << ' ' << cm.prior << ' ' << cm.samples << ' ' << cm.mixture.components()
        << '\n';
      for (std::size_t j = 0; j < cm.mixture.components(); ++j) {
        const Eigen::Vector3d& mu = cm.mixture.means[j];
        const Eigen::Matrix3d& v = cm.mixture.covariances[j];
        o << "component " << cm.mixture.weights[j] << ' ' << mu(0) << ' ' << mu(1) << ' ' << mu(2) << ' '
          << v(0, 0) << ' ' << v(0, 1) << ' ' << v(0, 2) << ' ' << v(1, 1) << ' ' << v(1, 2) << ' ' << v(2, 2)
          << '\n';
      }
    }
  }
  o << "end\n";
  return o.str();
}

ClassifierModel ParseModel(std::string_view text, const std::string& name) {
  Reader in(text, name);
  ReadHeader(in);
  ClassifierModel model;
  model.spec = ReadSpec(in);
  in.Next("scales", 1);
  const std::uint32_t n = in.Count(1, 64);
  const std::size_t expected = ClassifierCount(model.spec);
  if (n != expected)
    in.Fail("method " + ToString(model.spec.method) + " needs " + std::to_string(expected) +
            " scales, found " + std::to_string(n));
  for (std::uint32_t s = 0; s < n; ++s) {
    in.Next("scale", 8);
    ScaleClassifier sc;
    sc.radius_m = in.Number(1);
    sc.feature_mean = {in.Number(2), in.Number(3), in.Number(4)};
    sc.feature_scale = {in.Number(5), in.Number(6), in.Number(7)};
    if (!sc.feature_mean.allFinite() || !(sc.feature_scale.array() > 0).all() ||
        !sc.feature_scale.allFinite())
      in.Fail("feature standardisation must be finite with scales > 0");
    const std::uint32_t classes = in.Count(8, kClassCount);
    if (classes == 0) in.Fail("a scale needs at least one class");
    for (std::uint32_t c = 0; c < classes; ++c) {
      sc.classes.push_back(ReadClass(in));
      for (std::uint32_t o = 0; o < c; ++o)
        if (sc.classes[o].class_id == sc.classes.back().class_id) in.Fail("class listed twice in one scale");
    }
    model.scales.push_back(std::move(sc));
  }
  in.Next("end", 0);
  if (!in.AtEnd()) throw FormatError::InFile(name, "unexpected content after 'end'");
  return model;
}

void SaveModel(const std::filesystem::path& path, const ClassifierModel& model) {
  io::WriteFileAtomically(path, FormatModel(model));
}

ClassifierModel LoadModel(const std::filesystem::path& path) {
  return ParseModel(io::ReadWholeFile(path, 64u << 20), path.string());
}

}  // namespace facet::classify
