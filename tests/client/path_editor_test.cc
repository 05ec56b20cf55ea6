// PathEditor: Algorithm 1 strokes, append, undo/redo, presets and files.
#include "client/path_editor.h"

#include <glm/geometric.hpp>

#include "common/base/file_io.h"
#include "tests/util/test_util.h"

namespace motiongraph::client {
namespace {

TEST(PathEditorTest, StrokePlacesPointsAtFixedSpacing) {
  PathEditor editor(0.05);
  editor.BeginStroke({0.0, 0.0}, /*append=*/false);
  // One cursor jump of 1.02 m adds 20 points, each exactly 5 cm from the
  // previous one (a point is added only while the cursor is more than one
  // spacing away).
  EXPECT_EQ(editor.StrokeTo({1.02, 0.0}), 20);
  EXPECT_TRUE(editor.stroking());
  EXPECT_TRUE(editor.points().empty()) << "not committed before EndStroke";
  ASSERT_EQ(editor.display_points().size(), 21u);
  EXPECT_TRUE(editor.EndStroke());
  const auto& p = editor.points();
  ASSERT_EQ(p.size(), 21u);
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_NEAR(glm::distance(p[i - 1], p[i]), 0.05, 1e-12) << "point " << i;
  }
  EXPECT_NEAR(editor.length_m(), 1.0, 1e-9);
}

TEST(PathEditorTest, StrokeLagsTheCursorByLessThanOneSpacing) {
  PathEditor editor(0.1);
  editor.BeginStroke({0.0, 0.0}, false);
  editor.StrokeTo({0.0, 0.35});
  editor.EndStroke();
  ASSERT_EQ(editor.points().size(),
            4u);  // 0, 0.1, 0.2, 0.3: the last 5 cm are not drawn.
  EXPECT_NEAR(editor.points().back().y, 0.3, 1e-12);
}

TEST(PathEditorTest, ClickWithoutMovementIsNotAnEdit) {
  PathEditor editor;
  editor.BeginStroke({1.0, 1.0}, false);
  editor.StrokeTo({1.01, 1.0});
  EXPECT_FALSE(editor.EndStroke());
  EXPECT_TRUE(editor.points().empty());
  EXPECT_FALSE(editor.CanUndo());
}

TEST(PathEditorTest, ShiftStrokeAppendsFromTheEnd) {
  PathEditor editor(0.1);
  editor.SetPoints({{0.0, 0.0}, {1.0, 0.0}});
  editor.BeginStroke({1.0, 1.0}, /*append=*/true);
  editor.StrokeTo({1.0, 1.0});
  ASSERT_TRUE(editor.EndStroke());
  const auto& p = editor.points();
  ASSERT_GT(p.size(), 3u);
  EXPECT_EQ(p[0], glm::dvec2(0.0, 0.0));
  EXPECT_EQ(p[1], glm::dvec2(1.0, 0.0));
  EXPECT_NEAR(glm::distance(p[1], p[2]), 0.1, 1e-12)
      << "continues from the old end";
  // Undo restores the path before the append.
  ASSERT_TRUE(editor.Undo());
  EXPECT_EQ(editor.points().size(), 2u);
}

TEST(PathEditorTest, UndoRedoWalkTheHistory) {
  PathEditor editor;
  editor.SetPoints({{0, 0}, {1, 0}});
  editor.SetPoints({{0, 0}, {2, 0}});
  editor.Clear();
  EXPECT_TRUE(editor.points().empty());
  ASSERT_TRUE(editor.Undo());
  EXPECT_EQ(editor.points().back(), glm::dvec2(2, 0));
  ASSERT_TRUE(editor.Undo());
  EXPECT_EQ(editor.points().back(), glm::dvec2(1, 0));
  ASSERT_TRUE(editor.Undo());
  EXPECT_TRUE(editor.points().empty());
  EXPECT_FALSE(editor.Undo());
  ASSERT_TRUE(editor.Redo());
  EXPECT_EQ(editor.points().back(), glm::dvec2(1, 0));
  // A new edit forgets what could be redone.
  editor.SetPoints({{0, 0}, {3, 0}});
  EXPECT_FALSE(editor.CanRedo());
  EXPECT_FALSE(editor.Redo());
}

TEST(PathEditorTest, UnchangedEditsDoNotFillTheHistory) {
  PathEditor editor;
  editor.Clear();  // Already empty.
  EXPECT_FALSE(editor.CanUndo());
  editor.SetPoints({{0, 0}, {1, 0}});
  editor.SetPoints({{0, 0}, {1, 0}});
  ASSERT_TRUE(editor.Undo());
  EXPECT_FALSE(editor.CanUndo());
}

TEST(PathEditorTest, HistoryIsBounded) {
  PathEditor editor;
  for (int i = 0; i < PathEditor::kMaxUndo + 20; ++i)
    editor.SetPoints({{0, 0}, {i + 1.0, 0}});
  int undos = 0;
  while (editor.Undo()) ++undos;
  EXPECT_EQ(undos, PathEditor::kMaxUndo);
}

TEST(PathEditorTest, UndoDuringAStrokeAbandonsTheStroke) {
  PathEditor editor(0.1);
  editor.SetPoints({{0, 0}, {1, 0}});
  editor.BeginStroke({5, 5}, false);
  editor.StrokeTo({6, 5});
  ASSERT_TRUE(editor.Undo());
  EXPECT_FALSE(editor.stroking());
  EXPECT_TRUE(editor.points().empty());
  EXPECT_FALSE(editor.EndStroke());
}

TEST(PathEditorTest, ValidNeedsTwoDistinctPoints) {
  PathEditor editor;
  EXPECT_FALSE(editor.IsValid());
  editor.SetPoints({{1, 1}, {1, 1}});
  EXPECT_FALSE(editor.IsValid());
  editor.SetPoints({{1, 1}, {1, 2}});
  EXPECT_TRUE(editor.IsValid());
}

TEST(PathEditorTest, PresetsStartAtTheOriginAndHaveTheirSize) {
  for (int i = 0; i < kNumPathPresets; ++i) {
    const auto preset = static_cast<PathPreset>(i);
    const auto points = MakePresetPath(preset, DefaultPresetSize(preset));
    ASSERT_GE(points.size(), 2u) << PathPresetName(preset);
    PathEditor editor;
    editor.SetPoints(points);
    EXPECT_TRUE(editor.IsValid()) << PathPresetName(preset);
    EXPECT_GT(editor.length_m(), 5.0) << PathPresetName(preset);
  }
  const auto circle = MakePresetPath(PathPreset::kCircle, 4.0);
  EXPECT_NEAR(glm::length(circle.front()), 0.0, 1e-9);
  PathEditor editor;
  editor.SetPoints(circle);
  EXPECT_NEAR(editor.length_m(), 2.0 * 3.14159265 * 4.0, 0.05);
}

TEST(PathEditorTest, SaveAndLoadRoundTrip) {
  const std::string dir = ::motiongraph::testing::MakeTempDir("path_editor");
  for (const char* name : {"/p.json", "/p.csv"}) {
    PathEditor editor;
    editor.SetPoints({{0, 0}, {1.25, -0.5}, {2, 3}});
    ASSERT_OK(editor.Save(dir + name));
    PathEditor loaded;
    ASSERT_OK(loaded.Load(dir + name));
    ASSERT_EQ(loaded.points().size(), 3u) << name;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(glm::distance(loaded.points()[i], editor.points()[i]), 0.0,
                  1e-9)
          << name;
    }
    EXPECT_TRUE(loaded.CanUndo()) << "loading is an undoable edit";
  }
}

// Walk here, run there: a stroke asks for the kind it was drawn with, an
// appended stroke keeps the path's kinds before it, undo restores both, and
// segments asking for none take the fallback or their neighbours' kind.
TEST(PathEditorTest, StrokesAskForTheirKindsAndUndoKeepsThem) {
  PathEditor editor(0.1);
  editor.BeginStroke({0.0, 0.0}, /*append=*/false, "walk");
  editor.StrokeTo({0.0, 1.0});
  ASSERT_TRUE(editor.EndStroke());
  const std::size_t walked = editor.kinds().size();
  ASSERT_EQ(walked + 1, editor.points().size());
  for (const std::string& k : editor.kinds()) EXPECT_EQ(k, "walk");
  editor.BeginStroke({0.0, 2.0}, /*append=*/true, "run");
  EXPECT_EQ(editor.display_kinds().size() + 1, editor.display_points().size());
  editor.StrokeTo({0.0, 2.0});
  ASSERT_TRUE(editor.EndStroke());
  ASSERT_EQ(editor.kinds().size() + 1, editor.points().size());
  ASSERT_GT(editor.kinds().size(), walked);
  for (std::size_t i = 0; i < editor.kinds().size(); ++i)
    EXPECT_EQ(editor.kinds()[i], i < walked ? "walk" : "run") << i;
  EXPECT_EQ(editor.ResolvedKinds("idle"), editor.kinds()) << "all asked";
  ASSERT_TRUE(editor.Undo());
  EXPECT_EQ(editor.kinds().size(), walked);
  ASSERT_TRUE(editor.Redo());
  EXPECT_EQ(editor.kinds().back(), "run");
  // Relabelling is an edit too.
  editor.SetAllKinds("");
  EXPECT_TRUE(editor.ResolvedKinds().empty());
  EXPECT_EQ(editor.ResolvedKinds("walk").back(), "walk");
  ASSERT_TRUE(editor.Undo());
  EXPECT_EQ(editor.kinds().back(), "run");
  // A preset asks for what it is given; a new stroke replaces the kinds.
  editor.SetPoints({{0, 0}, {1, 0}, {2, 0}});
  EXPECT_EQ(editor.kinds(), (std::vector<std::string>{"", ""}));
  EXPECT_EQ(PathEditor::Resolve({"", "walk", "", "run", ""}, ""),
            (std::vector<std::string>{"walk", "walk", "walk", "run", "run"}));
  EXPECT_EQ(PathEditor::Resolve({"", "run"}, "walk"),
            (std::vector<std::string>{"walk", "run"}));
}

// A path file's per-segment labels are loaded (they were dropped, so a path
// asking to walk then run was walked all the way) and saved again.
TEST(PathEditorTest, PathFileLabelsAreKeptThroughLoadAndSave) {
  const std::string dir = ::motiongraph::testing::MakeTempDir("path_labels");
  ASSERT_OK(WriteFileAtomically(
      dir + "/wr.json",
      R"({"points": [[0, 0], [0, 10], [0, 30]], "labels": ["walk", "run"]})"));
  PathEditor editor;
  ASSERT_OK(editor.Load(dir + "/wr.json", "idle"));
  EXPECT_EQ(editor.kinds(), (std::vector<std::string>{"walk", "run"}));
  ASSERT_OK(editor.Save(dir + "/again.json"));
  PathEditor again;
  ASSERT_OK(again.Load(dir + "/again.json"));
  EXPECT_EQ(again.kinds(), editor.kinds());
  // A file without labels asks for the kind it is loaded with.
  ASSERT_OK(WriteFileAtomically(dir + "/plain.json",
                                R"({"points": [[0, 0], [0, 10], [0, 30]]})"));
  ASSERT_OK(again.Load(dir + "/plain.json", "run"));
  EXPECT_EQ(again.kinds(), (std::vector<std::string>{"run", "run"}));
}

TEST(PathEditorTest, LoadErrorsLeaveThePathAlone) {
  const std::string dir =
      ::motiongraph::testing::MakeTempDir("path_editor_bad");
  PathEditor editor;
  editor.SetPoints({{0, 0}, {1, 0}});
  EXPECT_STATUS(editor.Load(dir + "/missing.json"), absl::StatusCode::kNotFound,
                "missing.json");
  ASSERT_OK(
      WriteFileAtomically(dir + "/bad.json", "{\"points\": [[0, 0], [1]]}"));
  EXPECT_STATUS(editor.Load(dir + "/bad.json"),
                absl::StatusCode::kInvalidArgument, "bad.json");
  EXPECT_EQ(editor.points().size(), 2u);
}

TEST(PathEditorTest, SavingAnEmptyPathFails) {
  PathEditor editor;
  EXPECT_STATUS(editor.Save("/tmp/never-written.json"),
                absl::StatusCode::kFailedPrecondition, "two distinct points");
}

}  // namespace
}  // namespace motiongraph::client
