// Broken PLY files: each must raise FormatError naming the file and the line or byte offset.
#include <gtest/gtest.h>

#include "facet/io/atomic_file.hpp"
#include "facet/io/ply.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectFormatError;

void ExpectBadPly(const std::string& bytes, const std::string& where) {
  ExpectFormatError([&] { ParsePly(bytes, "broken.ply"); }, "broken.ply", where);
}

const std::string kVertex3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
const std::string kFace =
    "element face 1\nproperty list uchar int vertex_indices\n";

std::string Floats(int n) { return std::string(static_cast<std::size_t>(n) * 4, '\0'); }

template <typename T>
std::string Raw(T v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof(v));
}

TEST(PlyBadHeader, LinesAreNamed) {
  ExpectBadPly("", "broken.ply:1: not a PLY file");
  ExpectBadPly("PLY\n", "broken.ply:1: not a PLY file");
  ExpectBadPly("ply\nformat binary_middle_endian 1.0\nend_header\n", "broken.ply:2: unknown format");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
            "broken.ply:4: unknown property type 'float128'");
  ExpectBadPly("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "broken.ply:3: property before any element");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex -4\nend_header\n", "broken.ply:3:");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex nan\nend_header\n", "broken.ply:3:");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
            "broken.ply:5: duplicate property");
  ExpectBadPly("ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
            "broken.ply:4: list length type");
  ExpectBadPly("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n",
            "broken.ply:4: vertex indices must have an integer type");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "without end_header");
  ExpectBadPly("ply\nelement vertex 0\nend_header\n", "no format line");
  ExpectBadPly("ply\nformat ascii 1.0\nhello world\nend_header\n", "broken.ply:3: unknown header line");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex 5000000000\nproperty float x\nend_header\n",
            "broken.ply:3: vertex count 5000000000 exceeds");
}

TEST(PlyBadBinary, CountsAreCheckedAgainstTheFile) {
  const std::string h = "ply\nformat binary_little_endian 1.0\n" + kVertex3 + kFace + "end_header\n";
  // Element count huge: refused before allocating.
  const std::string huge = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                           "end_header\n";
  ExpectBadPly(huge + Floats(3), "broken.ply:byte " + std::to_string(huge.size()) +
                                  ": element 'vertex' declares 4000000000 records");
  // Truncated vertex data.
  ExpectBadPly(h + Floats(8), "element 'vertex' declares 3 records");
  // Face index out of range, at the byte of the bad index.
  const std::size_t at = h.size() + 36 + 1 + 8;
  ExpectBadPly(h + Floats(9) + "\x03" + Raw<std::int32_t>(0) + Raw<std::int32_t>(1) + Raw<std::int32_t>(3),
            "broken.ply:byte " + std::to_string(at) + ": face 0: vertex index 3 out of range (3 vertices)");
  ExpectBadPly(h + Floats(9) + "\x03" + Raw<std::int32_t>(0) + Raw<std::int32_t>(-1) + Raw<std::int32_t>(2),
            "vertex index -1 out of range");
  // List length 255 with truncated data.
  ExpectBadPly(h + Floats(9) + "\xFF" + Raw<std::int32_t>(0) + Raw<std::int32_t>(1),
            "broken.ply:byte " + std::to_string(h.size() + 37) + ": list of 255 items in face 0 runs past");
  // Negative list length with a signed length type.
  const std::string hs = "ply\nformat binary_little_endian 1.0\n" + kVertex3 +
                         "element face 1\nproperty list int int vertex_indices\nend_header\n";
  ExpectBadPly(hs + Floats(9) + Raw<std::int32_t>(-2), "negative list length -2");
  // Face element declared but absent.
  ExpectBadPly(h + Floats(9), "element 'face' declares 1 records");
  // An element with a list that is cut off.
  const std::string other = "ply\nformat binary_big_endian 1.0\nelement range_grid 2\nproperty list uchar int v\n"
                            "end_header\n";
  ExpectBadPly(other + "\x01" + Raw<std::int32_t>(7) + "\x05", "list of 5 items in range_grid 1 runs past");
  ExpectBadPly("ply\nformat binary_little_endian 1.0\nelement vertex 2\nend_header\n", "has no properties");
  // Big endian reads swap bytes: the same index 3 out of range when written big endian.
  const std::string hb = "ply\nformat binary_big_endian 1.0\n" + kVertex3 + kFace + "end_header\n";
  ExpectBadPly(hb + Floats(9) + "\x03" + std::string("\0\0\0\0\0\0\0\x01\0\0\0\x03", 12), "vertex index 3 out of range");
}

TEST(PlyBadAscii, LinesAreNamed) {
  const std::string h = "ply\nformat ascii 1.0\n" + kVertex3 + kFace + "end_header\n";  // 9 header lines
  EXPECT_EQ(ParsePly(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ok.ply").triangles.size(), 1u);
  ExpectBadPly(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "broken.ply:13: face 0: vertex index 3 out of range");
  ExpectBadPly(h + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "broken.ply:11: 'zero' is not a valid float for property y");
  ExpectBadPly(h + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "broken.ply:11: record has too few values");
  ExpectBadPly(h + "0 0 0\n1 0 0 5\n0 1 0\n3 0 1 2\n", "broken.ply:11: record has 4 values");
  ExpectBadPly(h + "0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n", "broken.ply:13: list length 255");
  ExpectBadPly(h + "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "broken.ply:13:");
  ExpectBadPly(h + "0 0 0\n1 0 0\n0 1 0\n", "broken.ply:13: element 'face' declares 1 records");
  ExpectBadPly(h + "0 0 0\n1 0 0\n" + std::string(10, '\n'), "broken.ply:22: file ends after 2 of 3 'vertex' records");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\nend_header\n1\n2\n",
            "broken.ply:6: element 'vertex' declares 1000000 records");
  ExpectBadPly("ply\nformat ascii 1.0\nelement vertex 1\nproperty uchar x\nend_header\n300\n", "broken.ply:6:");
}

TEST(PlyBadFile, ReadNamesThePath) {
  const auto path = facet::testing::ScratchDir() / "cut.ply";
  WriteFileAtomically(path, "ply\nformat binary_little_endian 1.0\n" + kVertex3 + "end_header\n" + Floats(5));
  ExpectFormatError([&] { ReadPly(path); }, path.string(), "element 'vertex'");
  EXPECT_THROW(ReadPlyMesh(path.parent_path() / "missing.ply"), IoError);
}

TEST(PlyBadFile, MutatedFilesNeverCrash) {
  TriangleMesh m;
  m.vertices = testing::RichCloud(false, 5);
  std::erase_if(m.vertices.extra, [](const ExtraField& f) { return f.count != 1; });
  for (std::uint32_t t = 0; t + 2 < m.vertices.size(); t += 2) {
    m.triangles.push_back({t, t + 1, t + 2});
    m.triangle_rgba.push_back(t * 77u);
    m.triangle_labels.push_back(t);
  }
  std::mt19937 rng(9);
  for (PlyEncoding e : {PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian, PlyEncoding::kBinaryBigEndian}) {
    const std::string good = EncodePly(m, e);
    for (int trial = 0; trial < 300; ++trial) {
      std::string bad = good;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < edits; ++k) bad[rng() % bad.size()] = static_cast<char>(rng());
      if (trial % 10 == 0) bad.resize(rng() % bad.size());
      try {
        ParsePly(bad, "mutant.ply").CheckConsistent();
      } catch (const FormatError&) {
      }
    }
  }
}

}  // namespace
}  // namespace facet::io
