// Tests of path files (JSON, CSV) and the path generators.
#include "common/synthesis/path_io.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "common/base/file_io.h"
#include "common/base/json.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

using ::absl::StatusCode;
using V = glm::dvec2;
constexpr double kPi = std::numbers::pi;
const StatusCode kBad = StatusCode::kInvalidArgument;

const std::vector<V> kSquare = {{0, 0}, {0, 2}, {2, 2}, {2, 0}, {0, 0}};
const std::vector<std::string> kSquareLabels = {"walk", "walk", "run", "walk"};

absl::StatusOr<PathFile> Json(absl::string_view text,
                              const PathLimits& limits = {}) {
  return ParsePathJson("p.json", text, limits);
}
absl::StatusOr<PathFile> Csv(absl::string_view text) {
  return ParsePathCsv("p.csv", text);
}

double PolylineLength(const std::vector<V>& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    len += glm::distance(p[i - 1], p[i]);
  return len;
}

// Shoelace area in (x, z): negative for counter-clockwise seen from +Y (with
// Y up, turning from +Z towards +X is a positive rotation about +Y).
double SignedArea(const std::vector<V>& p) {
  double a = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    a += p[i].x * p[i + 1].y - p[i + 1].x * p[i].y;
  }
  return a / 2;
}

TEST(PathIoTest, ParsesJsonObjectAndBareArray) {
  ASSERT_OK_AND_ASSIGN(
      PathFile f,
      Json(
          R"({"points": [[0, 0], [0, 2], [2, 2], [2, 0], [0, 0]],)"
          "\r\n"
          R"( "labels": ["walk", "walk", "run", "walk"], "spacing_m": 0.05})"));
  EXPECT_EQ(f.points, kSquare);
  EXPECT_EQ(f.labels, kSquareLabels);
  ASSERT_OK_AND_ASSIGN(PathFile bare, Json("[[1.5, -2e0], [3, 4]]"));
  EXPECT_EQ(bare.points, (std::vector<V>{{1.5, -2}, {3, 4}}));
  EXPECT_TRUE(bare.labels.empty());
  // Duplicates are kept (labels stay aligned); FromPolyline drops them.
  ASSERT_OK_AND_ASSIGN(PathFile dup, Json("[[0, 0], [0, 0], [0, 1]]"));
  EXPECT_EQ(dup.points.size(), 3u);
}

TEST(PathIoTest, ParsesCsvWithHeaderCrlfAndLabels) {
  ASSERT_OK_AND_ASSIGN(PathFile f, Csv("x,z\r\n0,0\r\n 0 , 2 \r\n2,2\r\n"));
  EXPECT_EQ(f.points, (std::vector<V>{{0, 0}, {0, 2}, {2, 2}}));
  EXPECT_TRUE(f.labels.empty());
  ASSERT_OK_AND_ASSIGN(PathFile nohdr, Csv("0,0\n1e-1,+3\n"));  // No header.
  EXPECT_EQ(nohdr.points, (std::vector<V>{{0, 0}, {0.1, 3}}));
  ASSERT_OK_AND_ASSIGN(PathFile l,
                       Csv("X,Z,Label\n0,0,\n0,2,walk\n# c\n\n2,2, run \n"));
  EXPECT_EQ(l.labels, (std::vector<std::string>{"walk", "run"}));
}

TEST(PathIoTest, AByteOrderMarkIsNotPartOfTheText) {
  // Spreadsheets write one before the header ("\xEF\xBB\xBFx" was read as
  // the first field and refused).
  ASSERT_OK_AND_ASSIGN(PathFile c, Csv("\xEF\xBB\xBFx,z\n0,0\n0,2\n"));
  EXPECT_EQ(c.points, (std::vector<V>{{0, 0}, {0, 2}}));
  ASSERT_OK_AND_ASSIGN(PathFile j, Json("\xEF\xBB\xBF[[0, 0], [0, 2]]"));
  EXPECT_EQ(j.points, (std::vector<V>{{0, 0}, {0, 2}}));
}

TEST(PathIoTest, ReadsFixtureFiles) {
  ASSERT_OK_AND_ASSIGN(PathFile j,
                       ReadPathFile(testing::FixturePath("paths/square.json")));
  EXPECT_EQ(j.points, kSquare);
  EXPECT_EQ(j.labels, kSquareLabels);
  ASSERT_OK_AND_ASSIGN(PathFile c,
                       ReadPathFile(testing::FixturePath("paths/square.csv")));
  EXPECT_EQ(c.points, kSquare);
  EXPECT_EQ(c.labels, kSquareLabels);
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(c.points));
  EXPECT_DOUBLE_EQ(p.length_m(), 8.0);
  EXPECT_STATUS(ReadPathFile("/nonexistent/walk.json"), StatusCode::kNotFound,
                "/nonexistent/walk.json");
  EXPECT_STATUS(ReadPathFile("walk.txt"), kBad,
                "walk.txt: unknown path file extension '.txt'");
  // A line's error names the file as given, folder and all.
  const std::string bad = testing::MakeTempDir("path_io") + "/bad.csv";
  ASSERT_OK(WriteFileAtomically(bad, "0,0\nnan,1\n"));
  EXPECT_STATUS(ReadPathFile(bad), kBad, bad + ":2: x: expected a finite");
}

TEST(PathIoTest, RejectsMalformedJsonPaths) {
  EXPECT_STATUS(Json(R"({"points": [[0,0],[NaN,1]]})"), kBad,
                "p.json:1:20: expected a JSON value, got 'NaN'");
  EXPECT_STATUS(Json("[[0,0],[1e999,1]]"), kBad, "p.json:1:9: number 1e999");
  EXPECT_STATUS(Json("[[0,0],[0,1],]"), kBad, "p.json:1:14: expected a value");
  EXPECT_STATUS(Json("[[0,0]]"), kBad,
                "p.json:1:1: path has 1 point, expected at least 2");
  EXPECT_STATUS(Json("[]"), kBad, "p.json:1:1: path has 0 points");
  EXPECT_STATUS(Json("[[1,2],[1,2],[1,2]]"), kBad,
                "p.json:1:1: all 3 points are the same, expected at least 2 "
                "distinct points");
  EXPECT_STATUS(Json("[[0,0],[0,1e6]]"), kBad,
                "p.json:1:1: path length 1e+06 m is over the limit of 10000 m");
  EXPECT_STATUS(Json("[[0,0],[0,0.001]]"), kBad,
                "path length 0.001 m is below the minimum of 0.01 m");
  EXPECT_STATUS(Json(R"([[0,0],["a",1]])"), kBad,
                "p.json:1:9: point 1: expected a number, got a string");
  EXPECT_STATUS(Json("[[0,0],[1,null]]"), kBad,
                "p.json:1:11: point 1: expected a number, got null");
  EXPECT_STATUS(Json("[[0,0],[1,2,3]]"), kBad,
                "p.json:1:8: point 1 has 3 values, expected 2 ([x, z])");
  EXPECT_STATUS(Json("[[0,0],[1]]"), kBad, "p.json:1:8: point 1 has 1 values");
  EXPECT_STATUS(Json("[[0,0],5]"), kBad,
                "p.json:1:8: point 1: expected [x, z], got a number");
  EXPECT_STATUS(Json("[0,0]"), kBad, "p.json:1:2: point 0: expected [x, z]");
  EXPECT_STATUS(Json("42"), kBad,
                "p.json:1:1: expected an object {\"points\": [[x, z], ...]} "
                "or an array of [x, z], got a number");
  EXPECT_STATUS(Json(" \"x\""), kBad, "p.json:1:2: expected an object");
  EXPECT_STATUS(
      Json(R"({"points": 5})"), kBad,
      "p.json:1:12: \"points\" must be an array of [x, z], got a number");
  EXPECT_STATUS(Json(R"({"labels": []})"), kBad,
                "p.json:1:1: missing \"points\"");
  EXPECT_STATUS(Json(R"({"points": [[0,0],[0,1]], "pionts": 1})"), kBad,
                "p.json:1:37: unknown key \"pionts\", expected \"points\"");
  EXPECT_STATUS(Json(R"({"points": [[0,0],[0,1],[1,1]], "labels": ["walk"]})"),
                kBad,
                "p.json:1:43: \"labels\" has 1 entries, expected 2 (one per "
                "segment)");
  EXPECT_STATUS(Json(R"({"points": [[0,0],[0,1]], "labels": "walk"})"), kBad,
                "p.json:1:37: \"labels\" must be an array of strings");
  EXPECT_STATUS(Json(R"({"points": [[0,0],[0,1]], "labels": [3]})"), kBad,
                "p.json:1:38: label: expected a string, got a number");
  EXPECT_STATUS(Json(R"({"points": [[0,0],[0,1]], "spacing_m": 0})"), kBad,
                "p.json:1:40: \"spacing_m\" must be a number in [0.0001, 10]");
  EXPECT_STATUS(Json("{\n\"points\":\n  [[0,0],\n   [0,0]]}"), kBad,
                "p.json:3:3: all 2 points are the same");
  PathLimits two;
  two.max_points = 2;
  EXPECT_STATUS(Json("[[0,0],[0,1],[0,2]]", two), kBad,
                "p.json:1:1: path has 3 points, over the limit of 2");
}

TEST(PathIoTest, RejectsMalformedCsvPaths) {
  EXPECT_STATUS(Csv("0,0\n1,abc\n"), kBad,
                "p.csv:2: z: expected a finite number, got 'abc'");
  EXPECT_STATUS(Csv("0,0\nnan,1\n"), kBad,
                "p.csv:2: x: expected a finite number, got 'nan'");
  EXPECT_STATUS(Csv("x,z\r\n0,0\r\n1,inf\r\n"), kBad,
                "p.csv:3: z: expected a finite number, got 'inf'");
  EXPECT_STATUS(Csv("0,0\n1,2,walk,4\n"), kBad,
                "p.csv:2: expected \"x,z\" or \"x,z,label\", got 4 fields");
  EXPECT_STATUS(Csv("0\n"), kBad, "p.csv:1: expected \"x,z\"");
  EXPECT_STATUS(Csv("0 1\n2 3\n"), kBad,
                "p.csv:1: expected \"x,z\" or \"x,z,label\", got 1 field "
                "(fields are separated by commas; this line has spaces)");
  EXPECT_STATUS(Csv("0;1\n2;3\n"), kBad, "this line has semicolons)");
  EXPECT_STATUS(Csv("0,0\n,1\n"), kBad, "p.csv:2: x: expected a finite number");
  EXPECT_STATUS(Csv("x,z\n0,0\n"), kBad, "p.csv: path has 1 point");
  EXPECT_STATUS(Csv(""), kBad, "p.csv: path has 0 points");
  EXPECT_STATUS(Csv("0,0\n0,0\n"), kBad, "p.csv: all 2 points are the same");
  EXPECT_STATUS(Csv("0,0\n0,50000\n"), kBad, "p.csv: path length 50000 m");
  EXPECT_STATUS(Csv("0,0\n0,1\nx,z\n"), kBad, "p.csv:3: x: expected a finite");
  EXPECT_STATUS(Csv("0,0,walk\n0,1,run\n"), kBad,
                "p.csv:1: the first point takes no label");
  EXPECT_STATUS(Csv("0,0\n0,1,walk\n1,1\n"), kBad, "p.csv:3: missing label");
  EXPECT_STATUS(Csv("0,0\n0,1\n1,1,walk\n"), kBad,
                "p.csv:3: label given, but earlier rows have none");
  EXPECT_STATUS(Csv("0,0\n\x01,2\n"), kBad, "p.csv:2: unexpected control byte");
}

TEST(PathIoTest, LabelStretchesMergeSegmentsAlongTheArc) {
  PathFile f;
  f.points = {{0, 0}, {0, 1}, {0, 1}, {0, 3}, {1, 3}};
  f.labels = {"walk", "walk", "walk", "run"};
  const std::vector<PathLabel> s = LabelStretches(f);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].label, "walk");
  EXPECT_DOUBLE_EQ(s[0].from_m, 0.0);
  EXPECT_DOUBLE_EQ(s[0].to_m, 3.0);  // the zero-length segment is skipped
  EXPECT_EQ(s[1].label, "run");
  EXPECT_DOUBLE_EQ(s[1].from_m, 3.0);
  EXPECT_DOUBLE_EQ(s[1].to_m, 4.0);
  f.labels.clear();
  EXPECT_TRUE(LabelStretches(f).empty());
}

TEST(PathIoTest, WritesAndReadsBackExactly) {
  const std::string dir = testing::MakeTempDir("path_io");
  PathFile f;
  f.points = {{0, 0}, {0.1, 1.0 / 3.0}, {-2.5e-7, 1234.5678901234}, {1, 1}};
  f.labels = {"walk", "run \"fast\"", "idle"};
  for (const char* name : {"/a.json", "/b.csv", "/C.JSON"}) {
    const std::string path = dir + name;
    ASSERT_OK(WritePathFile(path, f));
    ASSERT_OK_AND_ASSIGN(PathFile back, ReadPathFile(path));
    EXPECT_EQ(back.points, f.points) << name;  // Shortest round-trip digits.
    EXPECT_EQ(back.labels, f.labels) << name;
  }
  PathFile unlabelled;
  unlabelled.points = kSquare;
  ASSERT_OK(WritePathFile(dir + "/sq.csv", unlabelled));
  ASSERT_OK_AND_ASSIGN(std::string csv, ReadFile(dir + "/sq.csv"));
  EXPECT_EQ(csv, "x,z\n0,0\n0,2\n2,2\n2,0\n0,0\n");
  // PathToJson is valid JSON and parses back.
  const std::string json = PathToJson(f);
  EXPECT_OK(ParseJson("w.json", json));
  ASSERT_OK_AND_ASSIGN(PathFile again, ParsePathJson("w.json", json));
  EXPECT_EQ(again.points, f.points);
  EXPECT_EQ(PathToJson(unlabelled).find("labels"), std::string::npos);

  PathFile bad = f;
  bad.points[1].x = NAN;
  EXPECT_STATUS(WritePathFile(dir + "/n.json", bad), kBad,
                "point 1 is not finite");
  bad = f;
  bad.labels.pop_back();
  EXPECT_STATUS(WritePathFile(dir + "/l.json", bad), kBad,
                "2 labels for 4 points, expected one per segment");
  bad = f;
  bad.labels[0] = "a,b";
  EXPECT_STATUS(WritePathFile(dir + "/c.csv", bad), kBad,
                "label 0 'a,b' cannot be written to CSV");
  EXPECT_STATUS(WritePathFile(dir + "/x.txt", f), kBad,
                "unknown path file extension '.txt'");
}

TEST(PathGeneratorTest, CircleIsClosedCounterClockwiseFromOrigin) {
  for (double r : {0.5, 1.0, 3.0}) {
    const std::vector<V> c = CirclePath(r);
    EXPECT_EQ(c.front(), V(0, 0));
    EXPECT_EQ(c.back(), V(0, 0));
    for (V q : c) EXPECT_NEAR(glm::distance(q, V(r, 0)), r, 1e-12);
    EXPECT_NEAR(PolylineLength(c), 2 * kPi * r, 1e-3 * 2 * kPi * r);
    EXPECT_NEAR(SignedArea(c), -kPi * r * r, 2e-3 * kPi * r * r);
    ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(c));
    EXPECT_NEAR(p.TangentAt(0).x, 0.0, 0.06);  // Heading +Z...
    EXPECT_GT(p.TangentAt(0).y, 0.99);
    EXPECT_GT(p.TangentAt(0).x, 0.0);  // ...turning left, towards +X.
  }
  EXPECT_GE(CirclePath(1.0, 100).size(), 629u);  // Density is honoured.
}

TEST(PathGeneratorTest, LineAndZigzag) {
  const std::vector<V> l = LinePath(4.0);
  EXPECT_EQ(l, (std::vector<V>{{0, 0}, {0, 4}}));
  const std::vector<V> z = ZigzagPath(2.0, 5, kPi / 6);
  ASSERT_EQ(z.size(), 6u);
  EXPECT_EQ(z.front(), V(0, 0));
  EXPECT_NEAR(PolylineLength(z), 10.0, 1e-12);
  EXPECT_NEAR(z[1].x, 1.0, 1e-12);  // First leg leans towards +X.
  EXPECT_NEAR(z[2].x, 0.0, 1e-12);  // Then back.
  EXPECT_NEAR(z.back().y, 5 * 2.0 * std::cos(kPi / 6), 1e-12);
}

TEST(PathGeneratorTest, FigureEightHasTwoTangentLobes) {
  const double r = 1.5;
  const std::vector<V> f = FigureEightPath(r);
  EXPECT_EQ(f.front(), V(0, 0));
  EXPECT_EQ(f.back(), V(0, 0));
  EXPECT_NEAR(PolylineLength(f), 4 * kPi * r, 1e-3 * 4 * kPi * r);
  const std::size_t mid = (f.size() - 1) / 2;
  EXPECT_EQ(f[mid], V(0, 0));  // Crosses the origin between the lobes.
  for (std::size_t i = 0; i < f.size(); ++i) {
    const V centre = i <= mid ? V(r, 0) : V(-r, 0);
    EXPECT_NEAR(glm::distance(f[i], centre), r, 1e-12) << i;
  }
  // The lobes cancel: one counter-clockwise, one clockwise.
  EXPECT_NEAR(SignedArea(f), 0.0, 1e-9);
  EXPECT_GT(f[1].y, 0.0);        // Starts heading +Z...
  EXPECT_GT(f[mid + 1].y, 0.0);  // ...and crosses heading +Z again.
}

TEST(PathGeneratorTest, SpiralStartsAtOriginHeadingPlusZ) {
  const std::vector<V> s = SpiralPath(0.0, 2.0, 3.0);
  EXPECT_EQ(s.front(), V(0, 0));
  EXPECT_NEAR(glm::length(s.back()), 2.0, 1e-9);  // r0 = 0: centre = start.
  const V t0 = glm::normalize(s[1] - s[0]);
  EXPECT_GT(t0.y, 0.95);
  // Radius grows monotonically with r0 = 0 (centre at the origin).
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_GE(glm::length(s[i]), glm::length(s[i - 1]) - 1e-12);
  }
  // Equal radii: a circle traced `turns` times.
  const std::vector<V> c = SpiralPath(1.0, 1.0, 2.0);
  EXPECT_NEAR(PolylineLength(c), 4 * kPi, 1e-3 * 4 * kPi);
  EXPECT_LE(glm::length(c.back()), 1e-9);
}

TEST(PathGeneratorTest, PolygonPerimeters) {
  const std::vector<V> sq = PolygonPath(4, 1.0);
  ASSERT_EQ(sq.size(), 5u);
  EXPECT_EQ(sq.front(), V(0, 0));
  EXPECT_EQ(sq.back(), V(0, 0));
  EXPECT_NEAR(PolylineLength(sq), 4 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(sq[1].x, 0.0, 1e-12);  // First edge exactly along +Z.
  EXPECT_GT(sq[1].y, 0.0);
  EXPECT_LT(SignedArea(sq), 0.0);  // Counter-clockwise seen from +Y.
  const std::vector<V> star = PolygonPath(5, 1.0, 2);
  EXPECT_EQ(star.size(), 6u);
  EXPECT_NEAR(PolylineLength(star), 5 * 2 * std::sin(2 * kPi / 5), 1e-12);
  // gcd(6, 2) = 2: a triangle, closed after 3 edges of length sqrt(3).
  const std::vector<V> tri = PolygonPath(6, 1.0, 2);
  EXPECT_EQ(tri.size(), 4u);
  EXPECT_NEAR(PolylineLength(tri), 3 * std::sqrt(3.0), 1e-12);
}

TEST(PathGeneratorTest, NonsenseArgumentsGiveRejectedPaths) {
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    EXPECT_STATUS(Path::FromPolyline(CirclePath(bad)), kBad, "distinct points");
    EXPECT_STATUS(Path::FromPolyline(LinePath(bad)), kBad, "distinct points");
    EXPECT_STATUS(Path::FromPolyline(FigureEightPath(bad)), kBad, "distinct");
    EXPECT_STATUS(Path::FromPolyline(ZigzagPath(bad, 3, 0.5)), kBad,
                  "distinct");
    EXPECT_STATUS(Path::FromPolyline(PolygonPath(5, bad)), kBad, "distinct");
    EXPECT_STATUS(Path::FromPolyline(SpiralPath(bad, bad, 2)), kBad,
                  "distinct");
  }
  // Clamped, not rejected: too few vertices, silly densities.
  EXPECT_EQ(PolygonPath(1, 1.0).size(), 4u);  // A triangle.
  EXPECT_LE(CirclePath(1e6, 1e9).size(), 100000u);
  EXPECT_GE(CirclePath(1.0, -5).size(), 9u);
  EXPECT_EQ(ZigzagPath(1.0, -3, 0.5).size(), 2u);
}

}  // namespace
}  // namespace motiongraph
