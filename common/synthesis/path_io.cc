// Path files (JSON and CSV) and path generators.
//
// Decisions the header leaves open:
//  - A JSON object may hold only "points", "labels" and "spacing_m" (a typo
//    must not be silently ignored); "spacing_m" is checked (a number in
//    [1e-4, 10]) but PathFile does not keep it.
//  - CSV: '#' starts a comment (LineScanner). The optional third column names
//    the segment that ends at that row: the first row takes no label and, once
//    a row has one, every later row needs one.
//  - Points are kept as written (duplicates too, so labels stay aligned with
//    segments); Path::FromPolyline drops consecutive duplicates.
//  - WritePathFile picks the format from the extension (.json or .csv).
//  - Generators are total: a size that is not finite and positive gives a
//    degenerate path at the origin, which Path::FromPolyline rejects. Density
//    is clamped to [1, 1000] points per metre and a generator emits at most
//    100000 points.
#include "common/synthesis/path_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <numeric>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/base/file_io.h"
#include "common/base/json.h"
#include "common/base/status_macros.h"
#include "common/base/text_scanner.h"

namespace motiongraph {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMaxGeneratedPoints = 100000;

absl::Status ErrorAt(absl::string_view label, const JsonValue& v,
                     absl::string_view message) {
  return absl::InvalidArgumentError(
      absl::StrCat(label, ":", v.line(), ":", v.column(), ": ", message));
}

const char* TypeName(const JsonValue& v) {
  // Indexed by JsonValue::Type, in declaration order.
  static constexpr const char* kNames[] = {
      "null", "a boolean", "a number", "a string", "an array", "an object"};
  return kNames[static_cast<int>(v.type())];
}

// Checks what both formats share: point count, distinct points, length. `where`
// prefixes messages ("walk.json:2:13" or "walk.csv").
absl::Status ValidatePoints(absl::string_view where,
                            const std::vector<glm::dvec2>& points,
                            const PathLimits& limits) {
  auto error = [&](const auto&... parts) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": ", parts...));
  };
  if (points.size() < 2) {
    return error("path has ", points.size(), " point",
                 points.size() == 1 ? "" : "s", ", expected at least 2");
  }
  if (points.size() >
      static_cast<std::size_t>(std::max(limits.max_points, 0))) {
    return error("path has ", points.size(), " points, over the limit of ",
                 limits.max_points);
  }
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i)
    length += glm::distance(points[i - 1], points[i]);
  if (length == 0.0) {
    return error("all ", points.size(),
                 " points are the same, expected at least 2 distinct points");
  }
  if (!(length <= limits.max_length_m)) {
    return error("path length ", length, " m is over the limit of ",
                 limits.max_length_m, " m");
  }
  if (length < limits.min_length_m) {
    return error("path length ", length, " m is below the minimum of ",
                 limits.min_length_m, " m");
  }
  return absl::OkStatus();
}

absl::Status ParseJsonPoints(absl::string_view label, const JsonValue& array,
                             const PathLimits& limits,
                             std::vector<glm::dvec2>& out) {
  if (array.type() != JsonValue::Type::kArray) {
    return ErrorAt(label, array,
                   absl::StrCat("\"points\" must be an array of [x, z], got ",
                                TypeName(array)));
  }
  const auto& items = array.array();
  if (items.size() > static_cast<std::size_t>(std::max(limits.max_points, 0))) {
    return ErrorAt(
        label, array,
        absl::StrCat("path has ", items.size(), " points, over the limit of ",
                     limits.max_points));
  }
  out.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const JsonValue& p = items[i];
    if (p.type() != JsonValue::Type::kArray) {
      return ErrorAt(
          label, p,
          absl::StrCat("point ", i, ": expected [x, z], got ", TypeName(p)));
    }
    if (p.array().size() != 2) {
      return ErrorAt(label, p,
                     absl::StrCat("point ", i, " has ", p.array().size(),
                                  " values, expected 2 ([x, z])"));
    }
    for (const JsonValue& c : p.array()) {
      if (!c.is_number()) {
        return ErrorAt(label, c,
                       absl::StrCat("point ", i, ": expected a number, got ",
                                    TypeName(c)));
      }
    }
    out.emplace_back(p.array()[0].number(), p.array()[1].number());
  }
  return ValidatePoints(
      absl::StrCat(label, ":", array.line(), ":", array.column()), out, limits);
}

absl::Status ParseJsonLabels(absl::string_view label, const JsonValue& labels,
                             std::size_t num_points,
                             std::vector<std::string>& out) {
  if (labels.type() != JsonValue::Type::kArray) {
    return ErrorAt(label, labels,
                   absl::StrCat("\"labels\" must be an array of strings, got ",
                                TypeName(labels)));
  }
  if (labels.array().size() != num_points - 1) {
    return ErrorAt(label, labels,
                   absl::StrCat("\"labels\" has ", labels.array().size(),
                                " entries, expected ", num_points - 1,
                                " (one per segment)"));
  }
  for (const JsonValue& l : labels.array()) {
    if (l.type() != JsonValue::Type::kString) {
      return ErrorAt(
          label, l,
          absl::StrCat("label: expected a string, got ", TypeName(l)));
    }
    out.push_back(l.string());
  }
  return absl::OkStatus();
}

void AppendNumber(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] =
      std::to_chars(buf, buf + sizeof(buf), v);  // Shortest round-trip form.
  out.append(buf, ec == std::errc() ? ptr : buf);
}

absl::Status CheckWritable(const PathFile& file) {
  for (std::size_t i = 0; i < file.points.size(); ++i) {
    if (!std::isfinite(file.points[i].x) || !std::isfinite(file.points[i].y)) {
      return absl::InvalidArgumentError(
          absl::StrCat("point ", i, " is not finite"));
    }
  }
  if (!file.labels.empty() && file.labels.size() + 1 != file.points.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(file.labels.size(), " labels for ", file.points.size(),
                     " points, expected one per segment"));
  }
  return absl::OkStatus();
}

double Clamp(double v, double lo, double hi) {
  return std::isfinite(v) ? std::clamp(v, lo, hi) : lo;
}
// A size argument: finite and positive, or 0 (a degenerate path).
double Size(double v) { return std::isfinite(v) && v > 0.0 ? v : 0.0; }
int Samples(double length_m, double points_per_metre, int minimum) {
  const double n = std::ceil(length_m * Clamp(points_per_metre, 1.0, 1000.0));
  return static_cast<int>(
      std::clamp(n, static_cast<double>(minimum), kMaxGeneratedPoints - 1.0));
}

// Circle arc of radius r turning left (counter-clockwise seen from +Y) from the
// origin heading +Z (sign = +1, centre (r, 0)) or turning right (sign = -1,
// centre (-r, 0)); full turn, `n` steps, appended without the starting point.
void AppendLoop(double r, double sign, int n, std::vector<glm::dvec2>& out) {
  for (int k = 1; k < n; ++k) {
    const double theta = 2.0 * kPi * k / n;
    out.emplace_back(sign * r * (1.0 - std::cos(theta)), r * std::sin(theta));
  }
  out.emplace_back(0.0, 0.0);  // Closed exactly.
}

// For a CSV line without commas: what separates its fields instead, as a
// hint ("" if nothing does).
std::string SeparatorHint(absl::string_view line) {
  if (absl::StrContains(line, ',')) return "";
  const absl::string_view trimmed = TrimWhitespace(line);
  for (const auto& [c, name] : {std::pair<char, const char*>{';', "semicolons"},
                                {'\t', "tabs"},
                                {' ', "spaces"}}) {
    if (absl::StrContains(trimmed, c)) {
      return absl::StrCat(" (fields are separated by commas; this line has ",
                          name, ")");
    }
  }
  return "";
}

}  // namespace

absl::StatusOr<PathFile> ParsePathJson(absl::string_view label,
                                       absl::string_view text,
                                       const PathLimits& limits) {
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the text.
  absl::ConsumePrefix(&text, "\xEF\xBB\xBF");
  MG_ASSIGN_OR_RETURN(JsonValue root, ParseJson(label, text));
  PathFile file;
  if (root.type() == JsonValue::Type::kArray) {
    MG_RETURN_IF_ERROR(ParseJsonPoints(label, root, limits, file.points));
    return file;
  }
  if (root.type() != JsonValue::Type::kObject) {
    return ErrorAt(
        label, root,
        absl::StrCat(
            "expected an object {\"points\": [[x, z], ...]} or an array "
            "of [x, z], got ",
            TypeName(root)));
  }
  for (const auto& [key, value] : root.object()) {
    if (key != "points" && key != "labels" && key != "spacing_m") {
      return ErrorAt(
          label, value,
          absl::StrCat("unknown key \"", key,
                       "\", expected \"points\", \"labels\" or \"spacing_m\""));
    }
  }
  const JsonValue* points = root.Find("points");
  if (points == nullptr)
    return ErrorAt(label, root, "missing \"points\": [[x, z], ...]");
  MG_RETURN_IF_ERROR(ParseJsonPoints(label, *points, limits, file.points));
  if (const JsonValue* labels = root.Find("labels")) {
    MG_RETURN_IF_ERROR(
        ParseJsonLabels(label, *labels, file.points.size(), file.labels));
  }
  if (const JsonValue* spacing = root.Find("spacing_m")) {
    if (!spacing->is_number() ||
        !(spacing->number() >= 1e-4 && spacing->number() <= 10.0)) {
      return ErrorAt(label, *spacing,
                     "\"spacing_m\" must be a number in [0.0001, 10] metres");
    }
  }
  return file;
}

absl::StatusOr<PathFile> ParsePathCsv(absl::string_view label,
                                      absl::string_view text,
                                      const PathLimits& limits) {
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the text.
  absl::ConsumePrefix(&text, "\xEF\xBB\xBF");
  LineScanner scanner(label, text);
  PathFile file;
  bool first = true, labelled = false;
  while (scanner.NextNonBlank()) {
    MG_RETURN_IF_ERROR(scanner.CheckPrintable());
    std::vector<absl::string_view> fields = absl::StrSplit(scanner.line(), ',');
    for (auto& f : fields) f = TrimWhitespace(f);
    if (first && fields.size() >= 2 && fields.size() <= 3 &&
        motiongraph::EqualsIgnoreCase(fields[0], "x") &&
        motiongraph::EqualsIgnoreCase(fields[1], "z") &&
        (fields.size() == 2 ||
         motiongraph::EqualsIgnoreCase(fields[2], "label"))) {
      first = false;  // Header line.
      continue;
    }
    if (fields.size() < 2 || fields.size() > 3) {
      return scanner.Error(absl::StrCat(
          "expected \"x,z\" or \"x,z,label\", got ", fields.size(), " field",
          fields.size() == 1 ? "" : "s", SeparatorHint(scanner.line())));
    }
    if (file.points.size() >=
        static_cast<std::size_t>(std::max(limits.max_points, 0))) {
      return scanner.Error(
          absl::StrCat("more than ", limits.max_points, " points (the limit)"));
    }
    double xz[2];
    for (int c = 0; c < 2; ++c) {
      if (!ParseFiniteDouble(fields[c], &xz[c])) {
        return scanner.Error(absl::StrCat(c == 0 ? "x" : "z",
                                          ": expected a finite number, got ",
                                          QuoteToken(fields[c])));
      }
    }
    const bool has_label = fields.size() == 3 && !fields[2].empty();
    if (file.points.empty() && has_label) {
      return scanner.Error(
          "the first point takes no label (a label names the segment ending at "
          "its row)");
    }
    if (!file.points.empty()) {
      if (has_label && !labelled) {
        if (file.points.size() > 1)
          return scanner.Error("label given, but earlier rows have none");
        labelled = true;
      } else if (labelled && !has_label) {
        return scanner.Error("missing label (earlier rows have one)");
      }
      if (labelled) file.labels.emplace_back(fields[2]);
    }
    file.points.emplace_back(xz[0], xz[1]);
    first = false;
  }
  MG_RETURN_IF_ERROR(ValidatePoints(label, file.points, limits));
  return file;
}

std::vector<PathLabel> LabelStretches(const PathFile& file) {
  std::vector<PathLabel> out;
  if (file.labels.size() + 1 != file.points.size()) return out;
  double arc = 0;
  for (std::size_t i = 0; i < file.labels.size(); ++i) {
    const double len = glm::distance(file.points[i], file.points[i + 1]);
    if (!(len > 0)) continue;
    if (!out.empty() && out.back().label == file.labels[i] &&
        out.back().to_m == arc) {
      out.back().to_m = arc + len;
    } else {
      out.push_back({arc, arc + len, file.labels[i]});
    }
    arc += len;
  }
  return out;
}

absl::StatusOr<PathFile> ReadPathFile(const std::string& path,
                                      const PathLimits& limits) {
  const std::string ext = LowerExtension(path);
  if (ext != ".json" && ext != ".csv") {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": unknown path file extension '", ext,
                     "', expected .json or .csv"));
  }
  MG_ASSIGN_OR_RETURN(std::string text, ReadFile(path, JsonLimits().max_bytes));
  // Messages name the file as it was given (the base name alone did not say
  // which folder's nan.csv it was).
  return ext == ".json" ? ParsePathJson(path, text, limits)
                        : ParsePathCsv(path, text, limits);
}

std::string PathToJson(const PathFile& path) {
  std::string out = "{\n  \"points\": [";
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    out += i == 0 ? "\n    [" : ",\n    [";
    AppendNumber(out, path.points[i].x);
    out += ", ";
    AppendNumber(out, path.points[i].y);
    out += "]";
  }
  out += path.points.empty() ? "]" : "\n  ]";
  if (!path.labels.empty()) {
    JsonWriter labels;
    labels.BeginArray();
    for (const std::string& l : path.labels) labels.String(l);
    labels.EndArray();
    absl::StrAppend(&out, ",\n  \"labels\": ", labels.str());
  }
  out += "\n}\n";
  return out;
}

absl::Status WritePathFile(const std::string& path, const PathFile& file) {
  const std::string ext = LowerExtension(path);
  if (ext != ".json" && ext != ".csv") {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": unknown path file extension '", ext,
                     "', expected .json or .csv"));
  }
  absl::Status s = CheckWritable(file);
  if (!s.ok())
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", s.message()));
  if (ext == ".json") return WriteFileAtomically(path, PathToJson(file));
  std::string csv = file.labels.empty() ? "x,z\n" : "x,z,label\n";
  for (std::size_t i = 0; i < file.points.size(); ++i) {
    AppendNumber(csv, file.points[i].x);
    csv += ',';
    AppendNumber(csv, file.points[i].y);
    if (!file.labels.empty() && i > 0) {
      const std::string& l = file.labels[i - 1];
      if (l.empty() || TrimWhitespace(l) != l ||
          l.find_first_of(",#\r\n") != std::string::npos) {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ": label ", i - 1, " '", l,
                         "' cannot be written to CSV (empty, padded, or holds "
                         "',', '#' or a line break)"));
      }
      absl::StrAppend(&csv, ",", l);
    }
    csv += '\n';
  }
  return WriteFileAtomically(path, csv);
}

std::vector<glm::dvec2> CirclePath(double radius_m, double points_per_metre) {
  const double r = Size(radius_m);
  std::vector<glm::dvec2> out = {{0.0, 0.0}};
  AppendLoop(r, 1.0, Samples(2.0 * kPi * r, points_per_metre, 8), out);
  return out;
}

std::vector<glm::dvec2> LinePath(double length_m) {
  return {{0.0, 0.0}, {0.0, Size(length_m)}};
}

std::vector<glm::dvec2> FigureEightPath(double lobe_radius_m,
                                        double points_per_metre) {
  const double r = Size(lobe_radius_m);
  const int n = Samples(4.0 * kPi * r, points_per_metre, 16) / 2;  // Per lobe.
  std::vector<glm::dvec2> out = {{0.0, 0.0}};
  // Left lobe (centre (r, 0)), then the right lobe (centre (-r, 0)): the path
  // passes the origin heading +Z between them.
  AppendLoop(r, 1.0, n, out);
  AppendLoop(r, -1.0, n, out);
  return out;
}

std::vector<glm::dvec2> ZigzagPath(double leg_m, int segments,
                                   double angle_rad) {
  const double leg = Size(leg_m);
  const double a = std::isfinite(angle_rad) ? angle_rad : 0.0;
  const int n = std::clamp(segments, 1, kMaxGeneratedPoints - 1);
  std::vector<glm::dvec2> out = {{0.0, 0.0}};
  for (int k = 0; k < n; ++k) {
    // Rotating +Z by phi counter-clockwise about +Y gives (sin phi, cos phi):
    // the first leg leans towards +X.
    const double phi = k % 2 == 0 ? a : -a;
    out.push_back(out.back() + leg * glm::dvec2(std::sin(phi), std::cos(phi)));
  }
  return out;
}

std::vector<glm::dvec2> SpiralPath(double r0_m, double r1_m, double turns,
                                   double points_per_metre) {
  const double r0 = std::isfinite(r0_m) ? std::max(r0_m, 0.0) : 0.0;
  const double r1 = std::isfinite(r1_m) ? std::max(r1_m, 0.0) : 0.0;
  const double t = Clamp(turns, 0.0, 1000.0);
  const double sweep = 2.0 * kPi * t;
  const double b =
      sweep > 0.0 ? (r1 - r0) / sweep : 0.0;  // r(theta) = r0 + b * theta.
  // Counter-clockwise about the centre, starting at angle pi (so a circle would
  // start at the origin heading +Z), then rotated so the start tangent (-b, r0)
  // points along +Z.
  const glm::dvec2 tangent(-b, r0);
  const double tl = glm::length(tangent);
  const glm::dvec2 u = tl > 0.0 ? tangent / tl : glm::dvec2(0.0, 1.0);
  // Rotation taking u to +Z: columns are images of +X and +Z.
  auto rotate = [&](glm::dvec2 p) {
    return glm::dvec2(p.x * u.y - p.y * u.x, p.x * u.x + p.y * u.y);
  };
  const int n = Samples(sweep * 0.5 * (r0 + r1) + std::abs(r1 - r0),
                        points_per_metre, 16);
  std::vector<glm::dvec2> out;
  out.reserve(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double theta = sweep * k / n;
    const double r = r0 + b * theta;
    out.push_back(
        rotate(glm::dvec2(r0 - r * std::cos(theta), r * std::sin(theta))));
  }
  return out;
}

std::vector<glm::dvec2> PolygonPath(int vertices, double radius_m, int step) {
  const int n = std::clamp(vertices, 3, kMaxGeneratedPoints - 1);
  const int k = std::clamp(step, 1, n - 1);
  const double r = Size(radius_m);
  const double alpha = 2.0 * kPi * k / n;  // Angle subtended by one edge.
  // Vertex j sits at angle theta_j = -alpha/2 + j*alpha on the circle c(theta)
  // = C + r(-cos, sin), with C chosen so vertex 0 is the origin; the first edge
  // then points along +Z.
  const glm::dvec2 centre(r * std::cos(alpha / 2), r * std::sin(alpha / 2));
  const int edges = n / std::gcd(n, k);  // Closes after n / gcd(n, step) edges.
  std::vector<glm::dvec2> out = {{0.0, 0.0}};
  for (int j = 1; j < edges; ++j) {
    const double theta = -alpha / 2 + j * alpha;
    out.push_back(centre + r * glm::dvec2(-std::cos(theta), std::sin(theta)));
  }
  out.emplace_back(0.0, 0.0);
  return out;
}

}  // namespace motiongraph
