// The path the user edits: strokes drawn on the floor with seed Algorithm 1,
// presets, files, and an undo/redo history. GL-free so it is unit-tested
// without a window.
//
// Points are (x, z) in metres on the floor. Each segment carries the motion
// kind it asks for ("walk here, run there"): the kind selected when its
// stroke was drawn or its preset chosen, or the file's per-segment labels; ""
// asks for none. Every edit that changes the points or kinds (a finished
// stroke, a preset, a loaded file, Clear, relabelling) pushes the previous
// path on the undo stack; a stroke in progress is not an edit until
// EndStroke(). Redo is cleared by any new edit. The history is bounded
// (kMaxUndo snapshots; paths are at most a few thousand points, so copies are
// cheap).
#ifndef MOTIONGRAPH_CLIENT_PATH_EDITOR_H_
#define MOTIONGRAPH_CLIENT_PATH_EDITOR_H_

#include <deque>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "common/synthesis/path.h"

namespace motiongraph::client {

enum class PathPreset {
  kCircle,
  kLine,
  kFigureEight,
  kZigzag,
  kSpiral,
  kHexagon
};
inline constexpr int kNumPathPresets = 6;
// Display name ("Circle", "Figure eight", ...).
const char* PathPresetName(PathPreset preset);

// The points of a preset scaled by `size_m` (radius, length or lobe radius as
// the preset means it), starting at the origin and heading along +Z like
// common/path_io.h's generators.
std::vector<glm::dvec2> MakePresetPath(PathPreset preset, double size_m);
// A size at which CMU subject 16's walks follow the preset well (turns of at
// least ~4 m radius, corners of at most ~40 degrees): circle radius 4 m, line 8
// m, figure-eight lobes 5 m, ...
double DefaultPresetSize(PathPreset preset);

class PathEditor {
 public:
  static constexpr int kMaxUndo = 100;

  // `spacing_m` is Algorithm 1's fixed spacing between drawn points (> 0).
  explicit PathEditor(double spacing_m = 0.05) : spacing_(spacing_m) {}

  const std::vector<glm::dvec2>& points() const { return points_; }
  // Per segment (points() - 1 entries, none for fewer than two points): the
  // motion kind it asks for, "" for none.
  const std::vector<std::string>& kinds() const { return kinds_; }
  // Points and kinds shown while drawing: the committed path, or the stroke in
  // progress.
  const std::vector<glm::dvec2>& display_points() const {
    return stroking_ ? preview_ : points_;
  }
  const std::vector<std::string>& display_kinds() const {
    return stroking_ ? preview_kinds_ : kinds_;
  }
  // The labels a request sends for kinds(): a segment asking for none takes
  // `fallback` (the Motion choice), or without one the kind of the segment
  // before it (the first ones, of the first that asks); empty when none asks.
  std::vector<std::string> ResolvedKinds(
      const std::string& fallback = "") const {
    return Resolve(kinds_, fallback);
  }
  static std::vector<std::string> Resolve(std::vector<std::string> kinds,
                                          const std::string& fallback);
  double spacing_m() const { return spacing_; }
  bool stroking() const { return stroking_; }
  double length_m() const;
  // At least two distinct points: something a server accepts as a path.
  bool IsValid() const;

  // Starts a stroke at `start` whose segments ask for motion `kind` ("" for
  // none). With `append` and a non-empty path, the stroke continues from the
  // current end point instead (the cursor is then pulled from there by
  // Algorithm 1), and the path's segments keep their kinds.
  void BeginStroke(glm::dvec2 start, bool append, std::string kind = "");
  // Feeds a cursor position; returns the points added (Algorithm 1 may add 0 or
  // several).
  int StrokeTo(glm::dvec2 cursor);
  // Commits the stroke as one undoable edit. A stroke that produced fewer than
  // two points is dropped (a click is not a path). Returns whether the path
  // changed.
  bool EndStroke();
  // Abandons the stroke in progress; the path is unchanged.
  void CancelStroke();

  // Replaces the points (preset, loaded file) as one undoable edit, every
  // segment asking for `kind`.
  void SetPoints(std::vector<glm::dvec2> points, const std::string& kind = "");
  // Every segment asks for `kind` ("" for none), as one undoable edit.
  void SetAllKinds(const std::string& kind);
  void Clear();
  bool Undo();
  bool Redo();
  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }

  // Path files in common/path_io.h's formats (.json or .csv by extension), with
  // their per-segment labels (Save writes ResolvedKinds(fallback)). A file
  // without labels is loaded asking for `kind`. Load errors are the reader's
  // (NotFound, InvalidArgument with line and column); the path is unchanged
  // then.
  absl::Status Load(const std::string& file, const std::string& kind = "");
  absl::Status Save(const std::string& file,
                    const std::string& fallback = "") const;

 private:
  struct Snapshot {
    std::vector<glm::dvec2> points;
    std::vector<std::string> kinds;
  };
  void PushUndo();
  // Replaces the path as one undoable edit (nothing if it is the same).
  void Commit(std::vector<glm::dvec2> points, std::vector<std::string> kinds);
  Snapshot Take() { return {std::move(points_), std::move(kinds_)}; }
  void Restore(Snapshot s) {
    points_ = std::move(s.points);
    kinds_ = std::move(s.kinds);
  }
  double spacing_;
  std::vector<glm::dvec2> points_;
  std::vector<std::string> kinds_;
  std::deque<Snapshot> undo_;
  std::vector<Snapshot> redo_;
  PathDrawer drawer_{spacing_};
  // The path as it will be if the stroke ends now, and the new segments' kind.
  std::vector<glm::dvec2> preview_;
  std::vector<std::string> preview_kinds_;
  std::string stroke_kind_;
  bool stroking_ = false;
};

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_PATH_EDITOR_H_
