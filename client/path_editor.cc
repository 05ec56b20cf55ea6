// Path editing: Algorithm 1 strokes, presets, files and the undo history.
#include "client/path_editor.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <utility>

#include "common/base/status_macros.h"
#include "common/synthesis/path_io.h"

namespace motiongraph::client {

const char* PathPresetName(PathPreset preset) {
  switch (preset) {
    case PathPreset::kCircle:
      return "Circle";
    case PathPreset::kLine:
      return "Line";
    case PathPreset::kFigureEight:
      return "Figure eight";
    case PathPreset::kZigzag:
      return "Zigzag";
    case PathPreset::kSpiral:
      return "Spiral";
    case PathPreset::kHexagon:
      return "Hexagon";
  }
  return "?";
}

std::vector<glm::dvec2> MakePresetPath(PathPreset preset, double size_m) {
  const double s = std::max(size_m, 0.1);
  switch (preset) {
    case PathPreset::kCircle:
      return CirclePath(s);
    case PathPreset::kLine:
      return LinePath(s);
    case PathPreset::kFigureEight:
      return FigureEightPath(s);
    case PathPreset::kZigzag:
      // Legs of `s` metres, 20 degrees either side of +Z: a walkable slalom.
      return ZigzagPath(s, 6, 0.35);
    case PathPreset::kSpiral:
      return SpiralPath(0.43 * s, s, 1.5);
    case PathPreset::kHexagon:
      return PolygonPath(6, s, 1);
  }
  return {};
}

double DefaultPresetSize(PathPreset preset) {
  switch (preset) {
    case PathPreset::kCircle:
      return 4.0;
    case PathPreset::kLine:
      return 8.0;
    case PathPreset::kFigureEight:
      return 5.0;
    case PathPreset::kZigzag:
      return 4.0;
    case PathPreset::kSpiral:
      return 7.0;
    case PathPreset::kHexagon:
      return 5.0;
  }
  return 4.0;
}

double PathEditor::length_m() const {
  double length = 0.0;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    length += glm::distance(points_[i - 1], points_[i]);
  }
  return length;
}

bool PathEditor::IsValid() const {
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (points_[i] != points_[0]) return true;
  }
  return false;
}

std::vector<std::string> PathEditor::Resolve(std::vector<std::string> kinds,
                                             const std::string& fallback) {
  if (!fallback.empty()) {
    for (std::string& k : kinds) {
      if (k.empty()) k = fallback;
    }
  }
  const auto first =
      std::find_if(kinds.begin(), kinds.end(),
                   [](const std::string& k) { return !k.empty(); });
  if (first == kinds.end()) return {};
  std::string previous = *first;
  for (std::string& k : kinds) {
    if (k.empty())
      k = previous;
    else
      previous = k;
  }
  return kinds;
}

void PathEditor::BeginStroke(glm::dvec2 start, bool append, std::string kind) {
  stroking_ = true;
  stroke_kind_ = std::move(kind);
  if (append && !points_.empty()) {
    preview_ = points_;
    preview_kinds_ = kinds_;
  } else {
    preview_ = {start};
    preview_kinds_.clear();
  }
  drawer_.Begin(preview_.back());
  // When appending, the click itself pulls the path towards the cursor.
  if (append && !points_.empty()) StrokeTo(start);
}

int PathEditor::StrokeTo(glm::dvec2 cursor) {
  if (!stroking_) return 0;
  const int added = drawer_.AddCursor(cursor);
  const auto& drawn = drawer_.points();
  preview_.insert(preview_.end(), drawn.end() - added, drawn.end());
  preview_kinds_.insert(preview_kinds_.end(), added, stroke_kind_);
  return added;
}

bool PathEditor::EndStroke() {
  if (!stroking_) return false;
  stroking_ = false;
  std::vector<glm::dvec2> result = std::move(preview_);
  std::vector<std::string> kinds = std::move(preview_kinds_);
  preview_.clear();
  preview_kinds_.clear();
  drawer_.Clear();
  if (result.size() < 2 || (result == points_ && kinds == kinds_)) return false;
  Commit(std::move(result), std::move(kinds));
  return true;
}

void PathEditor::CancelStroke() {
  stroking_ = false;
  preview_.clear();
  preview_kinds_.clear();
  drawer_.Clear();
}

void PathEditor::Commit(std::vector<glm::dvec2> points,
                        std::vector<std::string> kinds) {
  kinds.resize(points.size() > 1 ? points.size() - 1 : 0);
  if (points == points_ && kinds == kinds_) return;
  PushUndo();
  points_ = std::move(points);
  kinds_ = std::move(kinds);
}

void PathEditor::SetPoints(std::vector<glm::dvec2> points,
                           const std::string& kind) {
  CancelStroke();
  std::vector<std::string> kinds(points.size() > 1 ? points.size() - 1 : 0,
                                 kind);
  Commit(std::move(points), std::move(kinds));
}

void PathEditor::SetAllKinds(const std::string& kind) {
  CancelStroke();
  Commit(points_, std::vector<std::string>(kinds_.size(), kind));
}

void PathEditor::Clear() {
  CancelStroke();
  if (points_.empty()) return;
  Commit({}, {});
}

bool PathEditor::Undo() {
  CancelStroke();
  if (undo_.empty()) return false;
  redo_.push_back(Take());
  Restore(std::move(undo_.back()));
  undo_.pop_back();
  return true;
}

bool PathEditor::Redo() {
  CancelStroke();
  if (redo_.empty()) return false;
  undo_.push_back(Take());
  Restore(std::move(redo_.back()));
  redo_.pop_back();
  return true;
}

void PathEditor::PushUndo() {
  undo_.push_back(Snapshot{points_, kinds_});
  while (undo_.size() > static_cast<std::size_t>(kMaxUndo)) undo_.pop_front();
  redo_.clear();
}

absl::Status PathEditor::Load(const std::string& file,
                              const std::string& kind) {
  MG_ASSIGN_OR_RETURN(PathFile loaded, ReadPathFile(file));
  CancelStroke();
  if (loaded.labels.empty()) {
    SetPoints(std::move(loaded.points), kind);
  } else {
    Commit(std::move(loaded.points), std::move(loaded.labels));
  }
  return absl::OkStatus();
}

absl::Status PathEditor::Save(const std::string& file,
                              const std::string& fallback) const {
  if (!IsValid()) {
    return absl::FailedPreconditionError(
        "the path needs at least two distinct points before it can be saved");
  }
  PathFile out;
  out.points = points_;
  out.labels = ResolvedKinds(fallback);
  return WritePathFile(file, out);
}

}  // namespace motiongraph::client
