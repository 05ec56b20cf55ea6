// Mocap discovery and loading for files and directory trees; the checks and
// grouping after reading are in mocap_checks.cc.
#include "common/io/mocap_loader.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <system_error>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"
#include "common/io/amc_reader.h"
#include "common/io/asf_reader.h"
#include "common/io/bvh_reader.h"
#include "common/io/mocap_checks.h"
#include "common/io/skeleton_pairing.h"

#ifndef MOTIONGRAPH_DEFAULT_DATA_DIR
#define MOTIONGRAPH_DEFAULT_DATA_DIR "../shared/mocap"
#endif

namespace motiongraph {
namespace fs = std::filesystem;
namespace {

// Iterative matcher with single-star backtracking; '[...]' sets with ranges
// and '!'; '\' makes the next character literal.
bool GlobOne(absl::string_view p, absl::string_view s) {
  std::size_t pi = 0, si = 0, star = absl::string_view::npos, mark = 0;
  auto match_set = [&](std::size_t& i, char c) -> bool {
    // p[i] == '['; on return i is past ']'.
    std::size_t j = i + 1;
    bool negate = j < p.size() && (p[j] == '!' || p[j] == '^');
    if (negate) ++j;
    bool hit = false;
    std::size_t start = j;
    while (j < p.size() && (p[j] != ']' || j == start)) {
      if (j + 2 < p.size() && p[j + 1] == '-' && p[j + 2] != ']') {
        if (c >= p[j] && c <= p[j + 2]) hit = true;
        j += 3;
      } else {
        if (c == p[j]) hit = true;
        ++j;
      }
    }
    i = j < p.size() ? j + 1 : j;
    return hit != negate;
  };
  while (si < s.size()) {
    if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
      continue;
    }
    if (pi < p.size()) {
      if (p[pi] == '?') {
        ++pi;
        ++si;
        continue;
      }
      if (p[pi] == '[') {
        std::size_t next = pi;
        if (match_set(next, s[si])) {
          pi = next;
          ++si;
          continue;
        }
      } else if (p[pi] == '\\' && pi + 1 < p.size()) {
        if (p[pi + 1] == s[si]) {
          pi += 2;
          ++si;
          continue;
        }
      } else if (p[pi] == s[si]) {
        ++pi;
        ++si;
        continue;
      }
    }
    if (star == absl::string_view::npos) return false;
    pi = star + 1;
    si = ++mark;
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

std::string Stem(const std::string& path) {
  std::string base = BaseName(path);
  return base.substr(0, base.find_last_of('.'));
}

bool IsMocapExtension(const std::string& ext) {
  return ext == ".asf" || ext == ".amc" || ext == ".bvh";
}

// Directories expand to their mocap files (recursively, sorted); files stay.
// ASF files given as files are the explicitly named skeletons.
absl::Status ExpandPaths(std::span<const std::string> paths, int max_files,
                         std::vector<std::string>* files,
                         std::vector<std::string>* explicit_asfs) {
  for (const std::string& path : paths) {
    std::error_code ec;
    fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st))
      return absl::NotFoundError(
          absl::StrCat(path, ": no such file or directory"));
    if (!fs::is_directory(st)) {
      files->push_back(path);
      if (LowerExtension(path) == ".asf") explicit_asfs->push_back(path);
      continue;
    }
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(
             path, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      if (IsMocapExtension(LowerExtension(it->path().string())))
        found.push_back(it->path().string());
      if (static_cast<int>(found.size()) > max_files) {
        return absl::ResourceExhaustedError(
            absl::StrCat(path, ": more than ", max_files, " mocap files"));
      }
    }
    if (ec)
      return absl::UnavailableError(
          absl::StrCat(path, ": cannot list: ", ec.message()));
    std::sort(found.begin(), found.end());
    files->insert(files->end(), found.begin(), found.end());
  }
  return absl::OkStatus();
}

class Loader {
 public:
  Loader(const MocapLoadOptions& o, std::vector<std::string> explicit_asfs)
      : o_(o), explicit_asfs_(std::move(explicit_asfs)) {}

  absl::StatusOr<int> LoadAsf(const std::string& path) {
    std::string key = fs::weakly_canonical(path).string();
    if (auto it = by_path_.find(key); it != by_path_.end()) return it->second;
    MG_ASSIGN_OR_RETURN(Skeleton sk, ReadAsfFile(path));
    const double m = sk.source().metres_per_unit;
    out_.skeletons.push_back(
        {path, std::make_shared<const Skeleton>(std::move(sk)),
         absl::StrFormat("ASF :units (%.6g m per unit)", m), "ASF :units"});
    const int index = static_cast<int>(out_.skeletons.size()) - 1;
    by_path_[key] = index;
    return index;
  }

  absl::Status LoadAmc(const std::string& path) {
    MG_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
    MG_ASSIGN_OR_RETURN(std::string asf,
                        FindSkeletonForAmc(path, text, explicit_asfs_));
    MG_ASSIGN_OR_RETURN(int sk, LoadAsf(asf));
    AmcReadOptions amc;
    amc.frame_rate_hz = o_.amc_frame_rate_hz;
    MG_ASSIGN_OR_RETURN(Clip clip, ParseAmc(BaseName(path), text,
                                            *out_.skeletons[sk].skeleton, amc));
    clip.source_path = path;
    AddClip(sk, std::move(clip));
    return absl::OkStatus();
  }

  absl::Status LoadBvh(const std::string& path) {
    BvhReadOptions bvh;
    std::string units, unit_name;
    if (o_.bvh_metres_per_unit > 0) {
      bvh.metres_per_unit = o_.bvh_metres_per_unit;
      unit_name = UnitName(bvh.metres_per_unit);
      units = absl::StrCat(unit_name, " (--bvh-scale)");
    } else {
      // Read in file units, measure the figure, then read in the likely unit.
      bvh.metres_per_unit = 1.0;
      MG_ASSIGN_OR_RETURN(BvhData raw, ReadBvhFile(path, bvh));
      if (o_.up_axis == UpAxis::kZ) ConvertZUpToYUp(raw.clip);
      // The longest extent, so a file lying on another up axis still gets
      // its unit (and then the up-axis warning of mocap_checks.cc).
      const FigureSize size = MeasureFigure(raw.skeleton, raw.clip);
      const UnitGuess guess =
          GuessLengthUnit(std::max(size.stature, size.extent_horizontal));
      bvh.metres_per_unit = guess.metres_per_unit;
      unit_name =
          guess.plausible ? std::string(guess.unit_name) : "centimetres";
      units = guess.plausible
                  ? absl::StrFormat(
                        "%s (guessed: in these units %s's figure is %.2f m "
                        "tall)",
                        guess.unit_name, fs::path(path).filename().string(),
                        guess.stature_m)
                  : absl::StrFormat(
                        "centimetres (no common unit makes its %.4g-unit "
                        "figure 1.0-2.5 m tall)",
                        std::max(size.stature, size.extent_horizontal));
    }
    MG_ASSIGN_OR_RETURN(BvhData data, ReadBvhFile(path, bvh));
    out_.skeletons.push_back(
        {path, std::make_shared<const Skeleton>(std::move(data.skeleton)),
         units, unit_name});
    AddClip(static_cast<int>(out_.skeletons.size()) - 1, std::move(data.clip));
    return absl::OkStatus();
  }

  MocapCollection& out() { return out_; }

 private:
  void AddClip(int skeleton, Clip clip) {
    if (o_.up_axis == UpAxis::kZ) ConvertZUpToYUp(clip);
    LoadedClip c;
    c.skeleton_index = skeleton;
    c.take = clip.name;
    c.clip = std::move(clip);
    out_.clips.push_back(std::move(c));
  }

  const MocapLoadOptions& o_;
  std::vector<std::string> explicit_asfs_;
  std::map<std::string, int> by_path_;
  MocapCollection out_;
};

// `status` of reading `path`, naming the file by that path: the readers name
// it by its base name ("16_16.amc:7807: ..."), which leaves a user with a
// folder of folders guessing which 16_16.amc.
absl::Status NamedByPath(const absl::Status& status, const std::string& path) {
  const std::string base = BaseName(path);
  std::string message(status.message());
  if (base != path && absl::StartsWith(message, base) &&
      message.size() > base.size() && message[base.size()] == ':') {
    message.replace(0, base.size(), path);
  } else if (!absl::StrContains(message, path)) {
    message = absl::StrCat(path, ": ", message);
  }
  return absl::Status(status.code(), message);
}

std::string NoClipsMessage(std::span<const std::string> paths,
                           const std::string& glob,
                           const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 12;
  std::vector<std::string> shown(
      names.begin(), names.begin() + std::min(names.size(), kShown));
  return absl::StrCat(
      "no clips in ", absl::StrJoin(paths, ", "), " match '", glob, "'",
      names.empty() ? " (no AMC or BVH files there)"
                    : absl::StrCat(" (", names.size(),
                                   " there: ", absl::StrJoin(shown, ", "),
                                   names.size() > kShown ? ", ..." : "", ")"));
}

}  // namespace

absl::Status CheckGlob(absl::string_view p) {
  // GlobMatch splits alternatives at every comma no backslash escapes, sets
  // included: a set must close before its alternative ends.
  auto alternative_end = [&](std::size_t from) {
    for (std::size_t k = from; k < p.size(); ++k) {
      if (p[k] == '\\') {
        ++k;
      } else if (p[k] == ',') {
        return k;
      }
    }
    return p.size();
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] == '\\') {
      ++i;
      continue;
    }
    if (p[i] != '[') continue;
    const std::size_t end = alternative_end(i);
    std::size_t j = i + 1;
    if (j < end && (p[j] == '!' || p[j] == '^')) ++j;
    if (j < end && p[j] == ']') ++j;  // A member, not the end.
    while (j < end && p[j] != ']') ++j;
    if (j == end && end < p.size()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "clip pattern '", p, "': the ',' at character ", end + 1,
          " separates alternatives, so the '[' at character ", i + 1,
          " is not closed: a set lists its members without commas ('[12]')"));
    }
    if (j == end) {
      return absl::InvalidArgumentError(
          absl::StrCat("clip pattern '", p, "': the '[' at character ", i + 1,
                       " has no closing ']'"));
    }
    i = j;
  }
  return absl::OkStatus();
}

bool GlobMatch(absl::string_view pattern, absl::string_view name) {
  if (pattern == name || GlobOne(pattern, name)) return true;
  // Alternatives at commas that no '\' escapes.
  std::size_t begin = 0;
  for (std::size_t i = 0; i <= pattern.size(); ++i) {
    if (i < pattern.size() && pattern[i] == '\\') {
      ++i;
      continue;
    }
    if (i == pattern.size() || pattern[i] == ',') {
      if (GlobOne(pattern.substr(begin, i - begin), name)) return true;
      begin = i + 1;
    }
  }
  return false;
}

std::string MocapDataDirectory() {
  const char* env = std::getenv("MOTIONGRAPH_DATA");
  if (env != nullptr && env[0] != '\0') return env;
  return MOTIONGRAPH_DEFAULT_DATA_DIR;
}

absl::StatusOr<MocapCollection> LoadMocap(std::span<const std::string> paths,
                                          const MocapLoadOptions& options) {
  // Rates and units as given on a command line: NaN and negatives are not
  // "guess" or "the default".
  if (!(options.amc_frame_rate_hz >= 1 && options.amc_frame_rate_hz <= 1000)) {
    return absl::InvalidArgumentError(
        absl::StrCat("AMC frame rate ", options.amc_frame_rate_hz,
                     " Hz (--amc-fps): expected [1, 1000]"));
  }
  if (!(options.bvh_metres_per_unit >= 0 &&
        options.bvh_metres_per_unit <= 1000)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "BVH scale ", options.bvh_metres_per_unit,
        " metres per unit (--bvh-scale): expected 0 (guess each file's unit) "
        "or a positive number up to 1000"));
  }
  std::vector<std::string> files, explicit_asfs;
  MG_RETURN_IF_ERROR(
      ExpandPaths(paths, options.max_files, &files, &explicit_asfs));
  Loader loader(options, explicit_asfs);
  // Skeletons first (each once), then motions.
  for (const std::string& f : files) {
    if (LowerExtension(f) == ".asf")
      MG_RETURN_IF_ERROR(loader.LoadAsf(f).status());
  }
  // A glob that is exactly some clip's name selects that clip alone, even if
  // it holds commas ("walk, fast" is a name, not two alternatives).
  bool literal = false;
  for (const std::string& f : files)
    literal |= !options.clip_glob.empty() && Stem(f) == options.clip_glob;
  if (!options.clip_glob.empty() && !literal)
    MG_RETURN_IF_ERROR(CheckGlob(options.clip_glob));
  absl::StatusCode first_skipped = absl::StatusCode::kInvalidArgument;
  std::vector<std::string> motion_names;
  for (const std::string& f : files) {
    const std::string ext = LowerExtension(f);
    if (ext == ".asf") continue;
    if (!IsMocapExtension(ext)) {
      return absl::InvalidArgumentError(absl::StrCat(
          f, ": unknown mocap file type: expected .asf, .amc or .bvh",
          ext == ".json" ? " (motion that synth or the client wrote as JSON "
                           "is for scripts; write .bvh to read it back)"
                         : ""));
    }
    motion_names.push_back(Stem(f));
    if (!options.clip_glob.empty() &&
        !(literal ? Stem(f) == options.clip_glob
                  : GlobMatch(options.clip_glob, Stem(f))))
      continue;
    const absl::Status read =
        ext == ".amc" ? loader.LoadAmc(f) : loader.LoadBvh(f);
    if (read.ok()) continue;
    const absl::Status named = NamedByPath(read, f);
    if (!options.skip_unreadable) {
      return absl::Status(
          named.code(),
          absl::StrCat(named.message(),
                       " (--skip-unreadable reads the other files without "
                       "the ones that cannot be read)"));
    }
    if (loader.out().skipped.empty()) first_skipped = named.code();
    loader.out().skipped.push_back(std::string(named.message()));
    loader.out().warnings.push_back(
        absl::StrCat("skipped, cannot be read: ", named.message()));
  }
  MocapCollection& out = loader.out();
  if (out.clips.empty() && !out.skipped.empty()) {
    // With the first file's code: a missing skeleton stays NotFound.
    return absl::Status(first_skipped,
                        absl::StrCat("none of the ", out.skipped.size(),
                                     " motion files could be read; the first: ",
                                     out.skipped[0]));
  }
  if (!options.clip_glob.empty() && out.clips.empty()) {
    return absl::NotFoundError(
        NoClipsMessage(paths, options.clip_glob, motion_names));
  }
  if (out.skeletons.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "no ASF, AMC or BVH files found in ", absl::StrJoin(paths, ", ")));
  }
  CheckAndGroupMocap(options, out);
  return std::move(out);
}

}  // namespace motiongraph
