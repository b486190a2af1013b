// PCD header: keyword lines up to DATA, validated before any payload is touched.
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_set>

#include "detail/text_cursor.hpp"
#include "pcd_internal.hpp"

namespace facet::io::detail {
namespace {

struct Line {
  std::size_t number = 0;
  std::vector<std::string_view> tokens;  // without the keyword
};

void Fail(const std::string& name, std::size_t line, const std::string& message) {
  throw FormatError::AtLine(name, line, message);
}

}  // namespace

PcdHeader ParsePcdHeader(std::string_view bytes, const std::string& name) {
  TextCursor cur(bytes, name);
  std::optional<Line> fields, sizes, types, counts, width, height, viewpoint, points;
  std::optional<Line> data;
  while (!data) {
    if (cur.AtEnd()) throw FormatError::InFile(name, "header ends without a DATA line (not a PCD file?)");
    const std::string_view text = cur.NextLine();
    std::vector<std::string_view> tokens = SplitWhitespace(text);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    Line line{cur.last_line(), std::vector<std::string_view>(tokens.begin() + 1, tokens.end())};
    std::optional<Line>* slot = nullptr;
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") slot = &fields;
    else if (key == "SIZE") slot = &sizes;
    else if (key == "TYPE") slot = &types;
    else if (key == "COUNT") slot = &counts;
    else if (key == "WIDTH") slot = &width;
    else if (key == "HEIGHT") slot = &height;
    else if (key == "VIEWPOINT") slot = &viewpoint;
    else if (key == "POINTS") slot = &points;
    else if (key == "DATA") slot = &data;
    else cur.FailLine("unknown header keyword '" + std::string(key.substr(0, 40)) + "'");
    if (slot->has_value()) cur.FailLine("duplicate " + std::string(key) + " line");
    *slot = std::move(line);
  }

  PcdHeader h;
  if (data->tokens.size() != 1) Fail(name, data->number, "DATA needs one of ascii, binary, binary_compressed");
  const std::string_view enc = data->tokens[0];
  if (enc == "ascii") h.encoding = PcdEncoding::kAscii;
  else if (enc == "binary") h.encoding = PcdEncoding::kBinary;
  else if (enc == "binary_compressed") h.encoding = PcdEncoding::kBinaryCompressed;
  else Fail(name, data->number, "unknown DATA encoding '" + std::string(enc.substr(0, 40)) + "'");
  h.data_offset = cur.offset();
  h.data_line = cur.line();

  if (!fields || fields->tokens.empty()) Fail(name, data->number, "missing FIELDS line before DATA");
  if (!sizes) Fail(name, fields->number, "missing SIZE line");
  const std::size_t nf = fields->tokens.size();
  auto check_arity = [&](const Line& l, const char* key) {
    if (l.tokens.size() != nf)
      Fail(name, l.number, std::string(key) + " has " + std::to_string(l.tokens.size()) + " entries for " +
                               std::to_string(nf) + " FIELDS");
  };
  check_arity(*sizes, "SIZE");
  if (types) check_arity(*types, "TYPE");
  if (counts) check_arity(*counts, "COUNT");

  // COUNT and POINTS are bounded by the file size later; here by what keeps the arithmetic exact.
  constexpr std::uint64_t kMaxCount = std::numeric_limits<std::uint32_t>::max();
  std::unordered_set<std::string> seen;
  for (std::size_t f = 0; f < nf; ++f) {
    Column c;
    c.name = std::string(fields->tokens[f]);
    std::int64_t size = 0;
    if (!ParseInt(sizes->tokens[f], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      Fail(name, sizes->number,
           "SIZE '" + std::string(sizes->tokens[f].substr(0, 40)) + "' of field " + c.name + " is not 1, 2, 4 or 8");
    // Old files may omit TYPE: floats then.
    const std::string_view letter = types ? types->tokens[f] : std::string_view("F");
    if (letter.size() != 1 || !PcdScalarType(letter[0], static_cast<std::size_t>(size), c.type))
      Fail(name, types ? types->number : sizes->number,
           "TYPE '" + std::string(letter.substr(0, 40)) + "' with SIZE " + std::to_string(size) + " of field " +
               c.name + " is not valid (I/U with 1, 2, 4, 8; F with 4, 8)");
    if (counts) {
      std::int64_t count = 0;
      if (!ParseInt(counts->tokens[f], count) || count < 1 || static_cast<std::uint64_t>(count) > kMaxCount)
        Fail(name, counts->number,
             "COUNT '" + std::string(counts->tokens[f].substr(0, 40)) + "' of field " + c.name + " is not > 0");
      c.count = static_cast<std::uint32_t>(count);
    }
    for (char ch : c.name)
      if (!std::isgraph(static_cast<unsigned char>(ch)))
        Fail(name, fields->number, "field name '" + c.name.substr(0, 40) + "' has a non-printable character");
    if (c.name != "_" && !seen.insert(c.name).second)
      Fail(name, fields->number, "duplicate field name '" + c.name.substr(0, 40) + "'");
    c.offset = static_cast<std::size_t>(h.point_size);
    h.point_size += static_cast<std::uint64_t>(size) * c.count;  // < 2^35 per field, no overflow
    h.values_per_point += c.count;
    h.columns.push_back(std::move(c));
  }

  constexpr std::uint64_t kMaxPoints = std::numeric_limits<std::uint32_t>::max();
  auto value_of = [&](const std::optional<Line>& l, const char* key) -> std::optional<std::uint64_t> {
    if (!l) return std::nullopt;
    if (l->tokens.size() != 1) Fail(name, l->number, std::string(key) + " needs exactly one value");
    std::int64_t v = 0;
    if (!ParseInt(l->tokens[0], v) || v < 0 || static_cast<std::uint64_t>(v) > kMaxPoints)
      Fail(name, l->number,
           std::string(key) + " '" + std::string(l->tokens[0].substr(0, 40)) + "' is not an integer in [0, 2^32)");
    return static_cast<std::uint64_t>(v);
  };
  const std::optional<std::uint64_t> w = value_of(width, "WIDTH");
  const std::optional<std::uint64_t> ht = value_of(height, "HEIGHT");
  const std::optional<std::uint64_t> np = value_of(points, "POINTS");
  if (!w && !np) Fail(name, data->number, "neither WIDTH nor POINTS given");
  h.points = np ? *np : *w * ht.value_or(1);
  const std::uint64_t wv = w ? *w : h.points;
  std::uint64_t hv = ht.value_or(1);
  if (hv == 0 && h.points == 0) hv = 1;
  if (wv * hv != h.points)
    Fail(name, points ? points->number : (height ? height->number : width->number),
         "WIDTH " + std::to_string(wv) + " × HEIGHT " + std::to_string(hv) + " != POINTS " +
             std::to_string(h.points));
  h.width = static_cast<std::uint32_t>(wv);
  h.height = static_cast<std::uint32_t>(hv);

  if (viewpoint) {
    double v[7];
    if (viewpoint->tokens.size() != 7) Fail(name, viewpoint->number, "VIEWPOINT needs 7 numbers tx ty tz qw qx qy qz");
    for (std::size_t i = 0; i < 7; ++i)
      if (!ParseDouble(viewpoint->tokens[i], v[i]) || !std::isfinite(v[i]))
        Fail(name, viewpoint->number,
             "VIEWPOINT value '" + std::string(viewpoint->tokens[i].substr(0, 40)) + "' is not a finite number");
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    const Eigen::Vector3d t(v[0], v[1], v[2]);
    // An all-zero quaternion (some writers) means "no rotation".
    h.viewpoint = q.norm() > 0.0 ? Pose3(q, t) : Pose3(Eigen::Quaterniond::Identity(), t);
  }
  return h;
}

}  // namespace facet::io::detail
