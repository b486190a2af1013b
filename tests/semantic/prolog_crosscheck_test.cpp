// Cross-check: the compiled program exported as Prolog, run by SWI-Prolog, gives the same
// fewest-nofeature labellings as Facet's solver (simulated rooms and random plane sets).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "facet/semantic/prolog_export.hpp"
#include "planes_support.hpp"
#include "room_support.hpp"
#include "support/test_data.hpp"

namespace facet::semantic {
namespace {

struct PrologAnswer {
  bool ran = false;
  long min_wildcards = -1;
  std::set<std::vector<std::string>> labellings;
};

PrologAnswer RunSwipl(const std::string& program, const std::string& name) {
  PrologAnswer a;
#ifdef FACET_SWIPL
  const std::filesystem::path file = facet::testing::ScratchDir() / (name + ".pl");
  std::ofstream(file) << program;
  const std::string cmd = "timeout 60 " + std::string(FACET_SWIPL) + " -q -g facet_solve -t halt " + file.string() + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return a;
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  a.ran = pclose(pipe) == 0;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("min_nofeature ", 0) == 0) {
      a.min_wildcards = std::stol(line.substr(14));
      continue;
    }
    std::istringstream words(line);
    std::vector<std::string> l;
    for (std::string w; words >> w;) l.push_back(w);
    a.labellings.insert(l);
  }
  if (!a.ran) ADD_FAILURE() << "swipl failed on " << file << ":\n" << out;
#else
  (void)program;
  (void)name;
#endif
  return a;
}

#ifdef FACET_SWIPL
#define FACET_REQUIRE_SWIPL()
#else
#define FACET_REQUIRE_SWIPL() GTEST_SKIP() << "swipl not found at configure time (Debian: swi-prolog-nox)"
#endif

// Facet's labellings of `planes` equal SWI-Prolog's.
void ExpectSameAsProlog(const std::vector<PlaneObservation>& planes, const std::string& name) {
  const Knowledge& k = DefaultKnowledge();
  const CompiledRelations rel = CompileRelations(planes, {});
  LabellingConfig c;
  c.max_labellings = 1'000'000;
  const LabellingResult ours = SolveLabelling(k, rel, planes, c);
  ASSERT_TRUE(ours.status == LabellingStatus::kOk || ours.status == LabellingStatus::kAmbiguous) << name;
  ASSERT_EQ(ours.labellings.size(), ours.equally_good) << name;
  std::set<std::vector<std::string>> mine;
  for (const Labelling& l : ours.labellings) mine.insert(testing::Names(k, l));
  const PrologAnswer theirs = RunSwipl(ExportProlog(k, rel), name);
  ASSERT_TRUE(theirs.ran) << name;
  EXPECT_EQ(theirs.min_wildcards, static_cast<long>(ours.labellings[0].wildcards)) << name;
  EXPECT_EQ(theirs.labellings, mine) << name << ": " << theirs.labellings.size() << " vs " << mine.size();
}

TEST(PrologCrossCheck, ExportReadsLikeThePaper) {
  const std::string p = ExportProlog(DefaultKnowledge(), CompileRelations(testing::BoxRoom(), {}));
  EXPECT_NE(p.find("parallel(X,_) :- X == nofeature."), std::string::npos);
  EXPECT_NE(p.find("labeling(P0,P1,P2,P3,P4,P5) :-"), std::string::npos);
  EXPECT_NE(p.find("parallel(P0,P1),under(P0,P1)"), std::string::npos);  // floor, ceiling
  EXPECT_NE(p.find("comb([X|T],[X|Comb]) :- comb(T,Comb)."), std::string::npos);
  EXPECT_THROW(ExportProlog(DefaultKnowledge(), CompileRelations({}, {})), std::invalid_argument);
}

TEST(PrologCrossCheck, HandMadeRooms) {
  FACET_REQUIRE_SWIPL();
  ExpectSameAsProlog(testing::BoxRoom(), "box_room");
  std::vector<PlaneObservation> cluttered = testing::BoxRoom();
  cluttered.push_back(testing::Obs(-Eigen::Vector3d::UnitX(), {5.9, 1.5, 1.0}, 900, 2.0, 0.9));
  cluttered.push_back(testing::Obs(Eigen::Vector3d::UnitZ(), {1.5, 0.8, 0.6}, 300, 0, 0.6));
  ExpectSameAsProlog(cluttered, "cluttered_room");
}

TEST(PrologCrossCheck, SimulatedRoom) {
  FACET_REQUIRE_SWIPL();
  const sensor::RayCaster caster(sensor::MakeRoom({}));
  testing::ScannedScene s;
  const Pose3 at(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.5, 2.0, 1.2));
  testing::AddScan(caster, at, at, 31, {}, s);
  ASSERT_GE(s.scene.planes.size(), 5u);
  ExpectSameAsProlog(s.scene.planes, "simulated_room");
}

TEST(PrologCrossCheck, RandomPlaneSets) {
  FACET_REQUIRE_SWIPL();
  for (std::uint64_t seed = 1; seed <= 14; ++seed)
    ExpectSameAsProlog(testing::RandomPlanes(4 + seed % 7, 100 + seed), "random_" + std::to_string(seed));
}

}  // namespace
}  // namespace facet::semantic
