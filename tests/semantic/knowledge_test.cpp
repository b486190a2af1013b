// Knowledge files: the default net (seed 003 fig. 2) and every kind of bad file.
#include <gtest/gtest.h>

#include <fstream>

#include "facet/core/error.hpp"
#include "facet/semantic/knowledge.hpp"
#include "support/test_data.hpp"

namespace facet::semantic {
namespace {

// The error message of parsing `text`, or "" when it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseKnowledge(text, "net.pl");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

const char* kDeclarations = "label(wall).\nlabel(floor).\nwildcard(nofeature).\n";

TEST(Knowledge, DefaultIsSeed003Net) {
  const Knowledge& k = DefaultKnowledge();
  EXPECT_EQ(k.labels, (std::vector<std::string>{"wall", "floor", "ceiling", "door"}));
  EXPECT_EQ(k.wildcard, "nofeature");
  const auto id = [&](const char* n) { return static_cast<std::size_t>(k.LabelId(n)); };
  // The parallel facts of fig. 2.
  EXPECT_TRUE(k.Holds(Relation::kParallel, id("floor"), id("floor")));
  EXPECT_TRUE(k.Holds(Relation::kParallel, id("ceiling"), id("floor")));
  EXPECT_TRUE(k.Holds(Relation::kParallel, id("wall"), id("wall")));
  EXPECT_FALSE(k.Holds(Relation::kParallel, id("wall"), id("floor")));
  EXPECT_TRUE(k.Holds(Relation::kOrthogonal, id("ceiling"), id("wall")));
  EXPECT_TRUE(k.Holds(Relation::kAbove, id("ceiling"), id("floor")));
  EXPECT_FALSE(k.Holds(Relation::kAbove, id("floor"), id("ceiling")));
  EXPECT_TRUE(k.Holds(Relation::kEqualHeight, id("floor"), id("floor")));
  EXPECT_FALSE(k.Holds(Relation::kOblique, id("wall"), id("wall")));
  for (std::size_t g = 0; g < kGroupCount; ++g) EXPECT_TRUE(k.group_used[g]);
}

TEST(Knowledge, ShippedFileEqualsCompiledDefault) {
  const std::filesystem::path file = std::filesystem::path(FACET_SOURCE_DIR) / "config/knowledge/indoor.pl";
  const Knowledge k = LoadKnowledge(file);
  EXPECT_EQ(k.labels, DefaultKnowledge().labels);
  EXPECT_EQ(k.unary, DefaultKnowledge().unary);
  EXPECT_EQ(k.binary, DefaultKnowledge().binary);
}

TEST(Knowledge, CommentsAndLayout) {
  const Knowledge k = ParseKnowledge(
      "% a comment\nlabel(wall). label(floor). /* block\ncomment */ wildcard(nofeature).\n"
      "orthogonal( wall ,floor ).orthogonal(floor,wall).\n",
      "net.pl");
  EXPECT_TRUE(k.Holds(Relation::kOrthogonal, 0, 1));
  EXPECT_TRUE(k.group_used[static_cast<std::size_t>(RelationGroup::kAngle)]);
  EXPECT_FALSE(k.group_used[static_cast<std::size_t>(RelationGroup::kHeight)]);
}

TEST(Knowledge, SyntaxErrorsNameTheLine) {
  EXPECT_EQ(ErrorOf(std::string(kDeclarations) + "parallel(wall, wall)\n"), "net.pl:4: expected '.' at the end of the fact parallel(...), found end of file");
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "\nparallel(wall wall).\n").find("net.pl:5: expected ',' or ')'"), std::string::npos);
  EXPECT_NE(ErrorOf("label(wall).\nlabel(floor)?\n").find("net.pl:2: unexpected character '?'"), std::string::npos);
  EXPECT_NE(ErrorOf("label(wall).\n/* never closed\n").find("net.pl:2: unterminated"), std::string::npos);
  EXPECT_NE(ErrorOf("label(wall).\nlabel().\n").find("net.pl:2: expected a label"), std::string::npos);
}

TEST(Knowledge, RulesAndVariablesAreRejectedWithAHint) {
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "parallel(X, _) :- X == nofeature.\n").find("net.pl:4: variables are not supported"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "wall(a) :- floor(b).\n").find("net.pl:4: rules"), std::string::npos);
}

TEST(Knowledge, UnknownRelationsAndLabels) {
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "besides(wall, floor).\n").find("net.pl:4: unknown relation 'besides/2'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "parallel(wall).\n").find("net.pl:4: parallel takes 2 label(s), got 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "parallel(wall, window).\n").find("net.pl:4: unknown label 'window'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "vertical(nofeature).\n").find("net.pl:4: the wildcard"), std::string::npos);
  EXPECT_NE(ErrorOf("label(wall).\nlabel(wall).\n").find("net.pl:2: label 'wall' is already declared on line 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("% nothing\n").find("no label declared"), std::string::npos);
}

TEST(Knowledge, Contradictions) {
  // Asserted and denied.
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "parallel(wall, wall).\n\\+ parallel(wall, wall).\n")
                .find("net.pl:5: contradiction: parallel(wall, wall) is asserted on line 4 and denied on line 5"),
            std::string::npos);
  // A symmetric relation without its converse; above without under.
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "orthogonal(wall, floor).\n")
                .find("net.pl:4: contradiction: orthogonal(wall, floor) needs its converse orthogonal(floor, wall)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "above(wall, floor).\nabove(floor, wall).\n")
                .find("above(wall, floor) needs its converse under(floor, wall)"),
            std::string::npos);
  // A horizontal floor cannot be parallel to a vertical wall.
  EXPECT_NE(ErrorOf(std::string(kDeclarations) +
                    "horizontal(floor).\nvertical(wall).\nparallel(floor, wall).\nparallel(wall, floor).\n")
                .find("net.pl:6: contradiction: no orientation admitted for floor and wall"),
            std::string::npos);
  // A label that no orientation admits can never be assigned.
  EXPECT_NE(ErrorOf(std::string(kDeclarations) + "horizontal(floor).\n").find("label 'wall' has no orientation fact"),
            std::string::npos);
}

TEST(Knowledge, MissingFileIsAnIoError) {
  EXPECT_THROW(LoadKnowledge(facet::testing::ScratchDir() / "missing.pl"), IoError);
}

}  // namespace
}  // namespace facet::semantic
