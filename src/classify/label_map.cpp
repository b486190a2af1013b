#include "facet/classify/label_map.hpp"

#include <stdexcept>

#include "detail/lines.hpp"
#include "facet/io/atomic_file.hpp"

namespace facet::classify {

std::string ClassName(std::uint32_t id) {
  switch (id) {
    case 1:
      return "vegetation";
    case 2:
      return "surface";
    case 3:
      return "linear";
    default:
      return "none";
  }
}

std::uint32_t ClassIdOf(std::string_view name) {
  for (std::uint32_t id = 1; id <= kClassCount; ++id)
    if (name == ClassName(id)) return id;
  return 0;
}

std::uint32_t LabelMap::operator()(std::uint32_t source_id) const {
  const auto it = to_class.find(source_id);
  return it == to_class.end() ? 0u : it->second;
}

LabelMap ParseLabelMap(std::string_view text, const std::string& name) {
  LabelMap map;
  for (const detail::Line& line : detail::TokenLines(text)) {
    if (line.tokens.size() != 2)
      throw FormatError::AtLine(
          name, line.number,
          "expected 'source_id class_name', found " + std::to_string(line.tokens.size()) + " columns");
    const auto id = detail::ParseToken<std::uint32_t>(line.tokens[0], name, line.number, "source id");
    const std::uint32_t cls = ClassIdOf(line.tokens[1]);
    if (cls == 0)
      throw FormatError::AtLine(
          name, line.number,
          "unknown class '" + std::string(line.tokens[1]) + "' (expected vegetation, surface or linear)");
    if (!map.to_class.emplace(id, cls).second)
      throw FormatError::AtLine(name, line.number, "source id " + std::to_string(id) + " is listed twice");
  }
  if (map.to_class.empty()) throw FormatError::InFile(name, "label map lists no id");
  return map;
}

LabelMap ReadLabelMap(const std::filesystem::path& path) {
  return ParseLabelMap(io::ReadWholeFile(path, 16u << 20), path.string());
}

LabelMap IdentityLabelMap() {
  LabelMap m;
  for (std::uint32_t id = 1; id <= kClassCount; ++id) m.to_class[id] = id;
  return m;
}

std::vector<std::uint32_t> IntegerField(const PointCloud& cloud, const std::string& field) {
  if (field == "label" && cloud.HasLabels()) return cloud.labels;
  const ExtraField* f = cloud.FindExtra(field);
  if (f == nullptr || f->count != 1 || IsFloatingPoint(f->type)) {
    std::string names;
    for (const auto& n : cloud.FieldNames()) names += " " + n;
    throw std::invalid_argument("no integer field '" + field + "' (fields:" + names + ")");
  }
  std::vector<std::uint32_t> out(f->values.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = f->values[i] > 0 ? static_cast<std::uint32_t>(f->values[i]) : 0u;
  return out;
}

std::vector<std::uint32_t> MapLabels(const std::vector<std::uint32_t>& labels, const LabelMap& map) {
  std::vector<std::uint32_t> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out[i] = map(labels[i]);
  return out;
}

}  // namespace facet::classify
