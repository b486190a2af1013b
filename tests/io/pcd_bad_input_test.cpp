// Broken PCD files: each must raise FormatError naming the file and the header line or byte.
#include <gtest/gtest.h>

#include <cstring>

#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectFormatError;

// Header lines: 1 VERSION, 2 FIELDS, 3 SIZE, 4 TYPE, 5 COUNT, 6 WIDTH, 7 HEIGHT, 8 VIEWPOINT, 9 POINTS, 10 DATA.
std::string Header(const std::string& size = "4 4 4", const std::string& type = "F F F",
                   const std::string& count = "1 1 1", const std::string& width = "2",
                   const std::string& height = "1", const std::string& viewpoint = "0 0 0 1 0 0 0",
                   const std::string& points = "2", const std::string& data = "ascii") {
  return "VERSION 0.7\nFIELDS x y z\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + width +
         "\nHEIGHT " + height + "\nVIEWPOINT " + viewpoint + "\nPOINTS " + points + "\nDATA " + data + "\n";
}

void ExpectBadPcd(const std::string& bytes, const std::string& where) {
  ExpectFormatError([&] { ParsePcd(bytes, "broken.pcd"); }, "broken.pcd", where);
}

TEST(PcdBadHeader, NumbersAreValidated) {
  ExpectBadPcd(Header("4 3 4"), "broken.pcd:3:");                       // SIZE 3
  ExpectBadPcd(Header("4 4"), "broken.pcd:3:");                         // SIZE arity
  ExpectBadPcd(Header("4 4 4", "F X F"), "broken.pcd:4:");              // TYPE X
  ExpectBadPcd(Header("4 2 4", "F F F"), "broken.pcd:4:");              // F with SIZE 2
  ExpectBadPcd(Header("4 4 4", "F F F", "1 0 1"), "broken.pcd:5:");     // COUNT 0
  ExpectBadPcd(Header("4 4 4", "F F F", "1 -3 1"), "broken.pcd:5:");    // COUNT negative
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "-1"), "broken.pcd:6:");   // WIDTH -1
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "nan"), "broken.pcd:6:");  // WIDTH nan
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2.5"), "broken.pcd:6:");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "99999999999"), "broken.pcd:6:");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "x"), "broken.pcd:7:");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "1", "0 0 nan 1 0 0 0"), "broken.pcd:8:");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "1", "0 0 0 1 0 0"), "broken.pcd:8:");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "1", "0 0 0 1 0 0 0", "3"), "broken.pcd:9:");  // POINTS lies
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "2", "0 0 0 1 0 0 0", "2"), "broken.pcd:9:");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "1", "0 0 0 1 0 0 0", "2", "binary_zip"), "broken.pcd:10:");
}

TEST(PcdBadHeader, StructureIsValidated) {
  ExpectBadPcd("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOLOR red\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
            "broken.pcd:5: unknown header keyword 'COLOR'");
  ExpectBadPcd("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\n", "DATA");  // no DATA line
  ExpectBadPcd("", "DATA");
  ExpectBadPcd("\x89PNG\r\n\x1a\n", "unknown header keyword");
  ExpectBadPcd("VERSION 0.7\nFIELDS x x z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
            "broken.pcd:2: duplicate field");
  ExpectBadPcd("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
            "broken.pcd:4: duplicate SIZE");
  ExpectBadPcd("VERSION 0.7\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", "FIELDS");
  ExpectBadPcd("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nHEIGHT 1\nDATA ascii\n1 2 3\n", "WIDTH");
}

TEST(PcdBadAscii, LinesAreNamed) {
  ExpectBadPcd(Header() + "1.5 2.5 3.5\n4.5 5.5\n", "broken.pcd:12: expected 3 values, found 2");
  ExpectBadPcd(Header() + "1 2 3\n4 5 6 7\n", "broken.pcd:12:");
  ExpectBadPcd(Header() + "1 2 3\n4 five 6\n", "broken.pcd:12: 'five' is not a valid F 4 value for field y");
  ExpectBadPcd(Header() + "1.5 2.5 3.5\n", "broken.pcd:12: ascii payload ends after 1 of 2 points");  // too short
  ExpectBadPcd(Header() + "1 2 3\n", "broken.pcd:11: ascii payload too short");
  ExpectBadPcd(Header() + "1 2 3\n4 5 6\n7 8 9\n", "broken.pcd:13: more data lines");
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "2", "1", "0 0 0 1 0 0 0", "2", "ascii"), "broken.pcd:11:");
  // A declared count that the remaining bytes cannot hold is refused before allocating.
  ExpectBadPcd(Header("4 4 4", "F F F", "1 1 1", "4000000000", "1", "0 0 0 1 0 0 0", "4000000000") + "1 2 3\n",
            "broken.pcd:11: ascii payload too short");
  ExpectBadPcd(Header("4 4 1", "F F U", "1 1 1") + "1 2 3\n4 5 256\n", "broken.pcd:12: '256' is not a valid U 1");
  ExpectBadPcd(Header("4 4 4", "F F I") + "1 2 3\n4 5 nan\n", "broken.pcd:12:");
}

std::string BinaryHeader(const std::string& encoding, const std::string& points = "4") {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + points +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + encoding + "\n";
}

TEST(PcdBadBinary, TruncatedPayload) {
  const std::string h = BinaryHeader("binary");
  ExpectBadPcd(h + std::string(47, '\0'), "broken.pcd:byte " + std::to_string(h.size() + 47) + ": binary payload truncated");
  ExpectBadPcd(BinaryHeader("binary", "4000000000") + std::string(48, '\0'), "binary payload truncated");
  EXPECT_NO_THROW(ParsePcd(h + std::string(48, '\0'), "ok.pcd"));
}

std::string Compressed(std::uint32_t compressed, std::uint32_t uncompressed, const std::string& lzf) {
  std::string s = BinaryHeader("binary_compressed");
  s.append(reinterpret_cast<const char*>(&compressed), 4);
  s.append(reinterpret_cast<const char*>(&uncompressed), 4);
  return s + lzf;
}

TEST(PcdBadBinary, CompressedSizesAreChecked) {
  const std::size_t at = BinaryHeader("binary_compressed").size();
  ExpectBadPcd(BinaryHeader("binary_compressed") + "abc", "byte " + std::to_string(at) + ": binary_compressed payload");
  // compressed size larger than the file
  ExpectBadPcd(Compressed(1000, 48, std::string(20, '\0')), "byte " + std::to_string(at) + ": compressed size 1000 exceeds");
  // uncompressed size disagreeing with POINTS × point size
  ExpectBadPcd(Compressed(4, 47, "\x03" "abc"), "byte " + std::to_string(at + 4) + ": uncompressed size 47");
  // a size that LZF cannot reach from so few bytes
  std::string big = "VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\nWIDTH 100000000\nPOINTS 100000000\nDATA binary_compressed\n";
  const std::uint32_t c = 3, u = 400000000;
  big.append(reinterpret_cast<const char*>(&c), 4);
  big.append(reinterpret_cast<const char*>(&u), 4);
  ExpectBadPcd(big + std::string("\x01\x00\x00", 3), "cannot come from 3 LZF bytes");
}

TEST(PcdBadBinary, LzfGarbage) {
  const std::size_t at = BinaryHeader("binary_compressed").size() + 8;
  // Back reference before the start of the output.
  ExpectBadPcd(Compressed(3, 48, "\xE0\xFF\xFF"), "byte " + std::to_string(at) + ": LZF data is corrupt");
  // Literal run longer than the input.
  ExpectBadPcd(Compressed(2, 48, std::string("\x1F\x00", 2)), "LZF data is corrupt");
  // Valid LZF that produces fewer bytes than declared.
  ExpectBadPcd(Compressed(4, 48, "\x02xyz"), "LZF data is corrupt");
  // Valid LZF that would produce more.
  std::string lit(1, '\x1F');
  lit += std::string(32, 'a');
  lit += '\x1F';
  lit += std::string(32, 'b');
  ExpectBadPcd(Compressed(static_cast<std::uint32_t>(lit.size()), 48, lit), "LZF data is corrupt");
}

TEST(PcdBadFile, ReadNamesThePath) {
  const auto path = facet::testing::ScratchDir() / "lying.pcd";
  WriteFileAtomically(path, BinaryHeader("binary") + std::string(10, '\0'));
  ExpectFormatError([&] { ReadPcd(path); }, path.string(), "binary payload truncated");
  EXPECT_THROW(ReadPcd(path.parent_path() / "missing.pcd"), IoError);
}

TEST(PcdBadFile, MutatedFilesNeverCrash) {
  // Single-byte corruptions of a small valid file in each encoding either parse or throw FormatError.
  const PointCloud cloud = testing::RichCloud(true, 3);
  std::mt19937 rng(42);
  for (PcdEncoding e : {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    const std::string good = EncodePcd(cloud, e);
    for (int trial = 0; trial < 300; ++trial) {
      std::string bad = good;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < edits; ++k) bad[rng() % bad.size()] = static_cast<char>(rng());
      if (trial % 10 == 0) bad.resize(rng() % bad.size());
      try {
        const PointCloud c = ParsePcd(bad, "mutant.pcd");
        c.CheckConsistent();
      } catch (const FormatError&) {
      }
    }
  }
}

}  // namespace
}  // namespace facet::io

namespace facet::io {
namespace {

// Found by the fuzzer: a binary_compressed file with no points and a COUNT > 1 field made the
// decoder offset a null buffer pointer. An empty cloud with the fields is the right answer.
TEST(PcdEdgeCases, EmptyCompressedCloudWithMultiCountField) {
  std::string bytes = Header("4 4 4", "F F F", "1 1 3", "0", "1", "0 0 0 1 0 0 0", "0", "binary_compressed");
  const std::uint32_t sizes[2] = {0, 0};
  bytes.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
  const PointCloud cloud = ParsePcd(bytes, "empty.pcd");
  EXPECT_EQ(cloud.size(), 0u);
  EXPECT_NO_THROW(cloud.CheckConsistent());
}

// From the fuzzer too: an 8-byte "t" field became an extra, was written as F 8 and read back into
// the float32 time member. Double-precision times now stay extras, with their precision.
TEST(PcdEdgeCases, DoubleTimeStaysDoubleThroughRoundTrips) {
  PointCloud c = PointCloud::Unorganized(2);
  c.AddExtra("t", FieldType::kFloat64).values = {1.7e9 + 0.123456, 1.7e9 + 0.654321};
  for (auto enc : {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    const PointCloud back = ParsePcd(EncodePcd(c, enc), "t.pcd");
    EXPECT_FALSE(back.HasTime());
    ASSERT_NE(back.FindExtra("t"), nullptr);
    EXPECT_EQ(back.FindExtra("t")->values, c.FindExtra("t")->values);
  }
}

// Also from the fuzzer: a field name with control bytes would not survive a write-read round trip.
TEST(PcdEdgeCases, NonPrintableFieldNameIsRejected) {
  std::string bytes = Header();
  bytes.replace(bytes.find("FIELDS x y z"), 12, std::string("FIELDS x y z\x01", 13));
  ExpectBadPcd(bytes, "broken.pcd:2:");
  // ... and the writer refuses to produce one.
  PointCloud c = PointCloud::Unorganized(1);
  c.AddExtra(std::string("a\x01", 2), FieldType::kUInt8);
  EXPECT_THROW(EncodePcd(c, PcdEncoding::kBinary), std::invalid_argument);
}

}  // namespace
}  // namespace facet::io
