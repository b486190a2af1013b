// Writes the seed corpus of every fuzz target into DIR/<target>/: small valid files made with
// Facet's own writers (so they follow the formats as the readers expect them), truncated copies
// of some, and a few hand-written edge cases (bad counts, missing sections, special values).
// scripts/fuzz.sh runs it before fuzzing; nothing of it is kept in the repository.
//
//   facet_make_seeds DIR
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/io/carmen.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/ply.hpp"
#include "facet/io/segcomp_raster.hpp"
#include "facet/io/text_formats.hpp"
#include "facet/io/threedtk.hpp"

namespace fs = std::filesystem;

namespace {

void Put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
}

std::string Gzip(const std::string& text) {
  z_stream z{};
  if (deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("zlib");
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A small cloud with the fields the PCD and PLY readers know.
facet::PointCloud SmallCloud(bool organized) {
  facet::PointCloud c = organized ? facet::PointCloud::Organized(4, 3) : facet::PointCloud::Unorganized(6);
  c.intensity.resize(c.size());
  c.labels.resize(c.size());
  c.rgba.resize(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto f = static_cast<float>(i);
    c.points[i] = Eigen::Vector3f(0.1f * f, -0.2f * f, 1.0f + 0.05f * f);
    c.intensity[i] = 10.0f * f;
    c.labels[i] = static_cast<std::uint32_t>(i % 3);
    c.rgba[i] = 0xFF102030u + static_cast<std::uint32_t>(i);
  }
  if (organized) c.points[5] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return c;
}

facet::TriangleMesh SmallMesh() {
  facet::TriangleMesh m;
  m.vertices = facet::PointCloud::Unorganized(4);
  m.vertices.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.triangle_labels = {1, 2};
  m.triangle_rgba = {0xFFFF0000u, 0xFF00FF00u};
  return m;
}

std::string Floats(const std::vector<float>& v) {
  std::string s(v.size() * sizeof(float), '\0');
  std::memcpy(s.data(), v.data(), s.size());
  return s;
}

// An SR_3D_View export of W×H pixels (sections of W values per row).
std::string Sr4000(std::uint32_t w, std::uint32_t h) {
  std::string s;
  const char* sections[] = {"Calibrated Distance", "Calibrated xVector", "Calibrated yVector", "Amplitude",
                            "Confidence map"};
  for (int k = 0; k < 5; ++k) {
    s += std::string("% ") + sections[k] + "\n";
    for (std::uint32_t v = 0; v < h; ++v) {
      for (std::uint32_t u = 0; u < w; ++u)
        s += std::to_string(k < 3 ? 0.5 + 0.1 * u - 0.05 * v : 100.0 + u) + (u + 1 < w ? " " : "\n");
    }
  }
  return s + "% additional data / time stamp [ms]\n31\t\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  try {
    using facet::io::PcdEncoding;
    using facet::io::PlyEncoding;
    for (const bool organized : {true, false}) {
      const std::string kind = organized ? "organized" : "unorganized";
      const facet::PointCloud c = SmallCloud(organized);
      Put(root / "pcd", "ascii_" + kind + ".pcd", facet::io::EncodePcd(c, PcdEncoding::kAscii));
      Put(root / "pcd", "binary_" + kind + ".pcd", facet::io::EncodePcd(c, PcdEncoding::kBinary));
      Put(root / "pcd", "compressed_" + kind + ".pcd", facet::io::EncodePcd(c, PcdEncoding::kBinaryCompressed));
    }
    Put(root / "pcd", "v5_rgb_padding.pcd",
        "VERSION .5\nFIELDS x y z rgb _\nSIZE 4 4 4 4 1\nTYPE F F F F U\nCOUNT 1 1 1 1 4\nWIDTH 2\nHEIGHT 1\n"
        "POINTS 2\nDATA ascii\n1 2 3 0 0 0 0 0\n4 5 6 1.5 1 2 3 4\n");

    const facet::TriangleMesh mesh = SmallMesh();
    Put(root / "ply", "mesh_ascii.ply", facet::io::EncodePly(mesh, PlyEncoding::kAscii));
    Put(root / "ply", "mesh_le.ply", facet::io::EncodePly(mesh, PlyEncoding::kBinaryLittleEndian));
    Put(root / "ply", "mesh_be.ply", facet::io::EncodePly(mesh, PlyEncoding::kBinaryBigEndian));
    Put(root / "ply", "polygons_other_elements.ply",
        "ply\nformat ascii 1.0\ncomment made by facet_make_seeds\nelement vertex 4\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
        "4 0 1 2 3\n0 2\n");

    Put(root / "xyz", "plain.xyz", "1 2 3\n4 5 6\n");
    Put(root / "xyz", "short.xyz", "1 2\n");
    Put(root / "xyz", "commented.xyz", "# x y z intensity label\n1.5 -2 3e-2 0.5 7\nnan nan nan 0 0\n");
    Put(root / "xyz", "crlf_six.xyz", "1 2 3 4 5 6\r\n\r\n7 8 9 10 11 12\r\n");
    Put(root / "xyz", "header.csv",
        "x,y,z,intensity,normal_x,normal_y,normal_z,ring,time,extra\n1,2,3,4,0,0,1,5,0.1,9\n");

    const std::string two = Floats({1, 2, 3, 0.5f, -1, -2, -3, 0.25f});
    Put(root / "kitti", "two.bin", two);
    Put(root / "kitti", "partial.bin", two.substr(0, 19));
    Put(root / "kitti", "organized.bin", std::string(1, '\x02') + Floats({1, 2, 3, 0, 4, 5, 6, 1, 7, 8, 9, 2, 0, 0, 0, 3}));

    Put(root / "oakland", "header.xyz_label_conf",
        "#File format: x y z label_id confidence\n#  1000 -- to_label\n223.58 234.1 5.38 1001 2\n-1 2.5 3 1203 2\n");
    Put(root / "oakland", "bad_columns.xyz_label_conf", "1 2 3 4 5\n1 2 3 4\n");
    Put(root / "oakland", "limits.xyz_label_conf", "0 0 0 0 0\n1e3 -1e-3 nan 4294967295 -2147483648\n");

    Put(root / "sr4000", "frame_1x1.dat", Sr4000(1, 1));
    const std::string four_by_three = Sr4000(4, 3);
    Put(root / "sr4000", "frame_4x3.dat", four_by_three);
    Put(root / "sr4000", "short_row.dat", four_by_three.substr(0, four_by_three.size() / 2));
    Put(root / "sr4000", "missing_section.dat", "% Calibrated Distance\n1 2\n% Calibrated xVector\n1 2\n");

    const fs::path t = root / "threedtk";
    fs::create_directories(t);
    facet::PointCloud scan = SmallCloud(false);
    facet::io::Write3dtkScan(t / "scan.3d", scan);
    scan.intensity.clear();
    facet::io::Write3dtkScan(t / "scan_xyz.3d", scan);
    const facet::Pose3 pose(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())), {1, 2, 3});
    facet::io::Write3dtkPose(t / "pose.pose", pose);
    facet::io::Write3dtkFrames(t / "frames.frames", {facet::Pose3(), pose});
    Put(t, "bad_frames.frames", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\n");

    facet::io::Raster16 ramp{4, 3, {}};
    for (std::uint16_t k = 0; k < 12; ++k) ramp.pixels.push_back(static_cast<std::uint16_t>(1000 + 250 * k));
    const facet::io::Raster16 one{1, 1, {1234}};
    Put(root / "depth", "ramp_4x3.png", facet::io::EncodePng16(ramp));
    Put(root / "depth", "one.png", facet::io::EncodePng16(one));
    const std::string tiff = facet::io::EncodeTiff16(ramp);
    Put(root / "depth", "ramp_4x3.tiff", tiff);
    Put(root / "depth", "one.tiff", facet::io::EncodeTiff16(one));
    Put(root / "depth", "cut.tiff", tiff.substr(0, tiff.size() - 30));

    facet::io::CarmenLog log;
    facet::LaserScan2D s;
    s.timestamp_s = 0.6;
    s.angle_min_rad = -1.5707963;
    s.angle_increment_rad = 3.1415926 / 3.0;
    s.max_range_m = 50.0;
    s.ranges_m = {1.0f, 2.0f, 50.0f, 3.5f};
    log.scans.push_back(s);
    log.odometry.push_back({0.1, facet::Pose2{}, 0.0, 0.0});
    log.params["robot_front_laser_max"] = "50";
    const std::string text = facet::io::EncodeCarmenLog(log);
    Put(root / "carmen", "flaser.log", text);
    Put(root / "carmen", "flaser.log.gz", Gzip(text));
    Put(root / "carmen", "two_members.log.gz", Gzip(text) + Gzip("ODOM 1 2 0.3 0.5 0.1 0 12.6 h 12.6\n"));
    Put(root / "carmen", "bad_count.log", "FLASER 1000 1 2 3\n");
    Put(root / "carmen", "robotlaser.log",
        "ROBOTLASER1 0 -1.5 3 0.75 30 0.01 0 5 1 2 3 4 30 0 0.1 0 0 1 2 0.3 0 0 0 0 0 12.5 nohost 12.5\n"
        "ODOM 1 2 0.3 0.5 0.1 0 12.6 h 12.6\n");

    facet::io::SunRaster gray8{4, 2, 8, {0, 1, 2, 3, 4, 5, 6, 7}};
    facet::io::SunRaster gray16{3, 2, 16, {0, 1000, 2000, 30000, 40000, 65535}};
    Put(root / "sunraster", "gray8.ras", facet::io::EncodeSunRaster(gray8));
    Put(root / "sunraster", "gray16.ras", facet::io::EncodeSunRaster(gray16));
    const std::string cut = facet::io::EncodeSunRaster(gray8);
    Put(root / "sunraster", "cut.ras", cut.substr(0, cut.size() - 3));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facet_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
