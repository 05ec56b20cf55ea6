// Derived mocap corpora for the "your own motion capture" tests (issue 13),
// made at run time from the real data in $MOTIONGRAPH_DATA into a temp
// directory (never committed): subject-16 clips rewritten by the BVH writer
// in any unit, AMC files renamed to Vicon's Subject.Take.AMC style, and an AMC
// with a teleport injected.
#ifndef MOTIONGRAPH_TESTS_COMMON_IO_MOCAP_CORPUS_H_
#define MOTIONGRAPH_TESTS_COMMON_IO_MOCAP_CORPUS_H_

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/base/file_io.h"
#include "common/io/bvh_writer.h"
#include "common/io/mocap_loader.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {

// Writes the subject-16 clips matching `glob` as "<clip>.bvh" into `dir`, in
// units of `metres_per_unit` metres. Returns the number written (0 on error,
// which the caller's expectations then catch).
inline int WriteBvhCorpus(const std::string& dir, const std::string& glob,
                          double metres_per_unit) {
  MocapLoadOptions o;
  o.clip_glob = glob;
  o.split_at_jumps = false;  // The takes as they are.
  std::vector<std::string> paths{DataPath("16")};
  absl::StatusOr<MocapCollection> m = LoadMocap(paths, o);
  EXPECT_TRUE(m.ok()) << m.status();
  if (!m.ok()) return 0;
  std::filesystem::create_directories(dir);
  BvhWriteOptions w;
  w.metres_per_unit = metres_per_unit;
  int n = 0;
  for (const LoadedClip& c : m->clips) {
    const absl::Status s =
        WriteBvhFile(dir + "/" + c.clip.name + ".bvh",
                     *m->skeletons[c.skeleton_index].skeleton, c.clip, w);
    EXPECT_TRUE(s.ok()) << s;
    n += s.ok();
  }
  return n;
}

// Copies a file under a new name.
inline void CopyAs(const std::string& from, const std::string& to) {
  std::filesystem::copy_file(from, to,
                             std::filesystem::copy_options::overwrite_existing);
}

// The text of an AMC with `shift` file units added to the root's first value
// (X position) in every frame numbered `first_frame` (1-based, as in the
// file) or later: a take glued to another one, a teleport.
inline std::string AmcWithTeleport(const std::string& text, int first_frame,
                                   double shift) {
  std::vector<std::string> lines = absl::StrSplit(text, '\n');
  int frame = 0;
  int shifted = 0;
  for (std::string& line : lines) {
    int number = 0;
    if (absl::SimpleAtoi(line, &number)) {
      frame = number;
      continue;
    }
    if (frame < first_frame || !absl::StartsWith(line, "root ")) continue;
    std::vector<std::string> v = absl::StrSplit(line, ' ', absl::SkipEmpty());
    double x = 0;
    EXPECT_TRUE(v.size() >= 2 && absl::SimpleAtod(v[1], &x)) << line;
    v[1] = absl::StrCat(x + shift);
    line = absl::StrJoin(v, " ");
    ++shifted;
  }
  EXPECT_GT(shifted, 0) << "no frame at or after " << first_frame;
  return absl::StrJoin(lines, "\n");
}

// Writes `text` to `path` (a test failure if it cannot).
inline void WriteText(const std::string& path, const std::string& text) {
  EXPECT_TRUE(WriteFileAtomically(path, text).ok()) << path;
}

// The text of an AMC with every other frame left out and the rest numbered
// 1, 2, ...: the take as a system recording at half the rate would write it.
inline std::string AmcAtHalfRate(const std::string& text) {
  std::vector<std::string> lines = absl::StrSplit(text, '\n');
  std::vector<std::string> out;
  int frame = 0;
  for (const std::string& line : lines) {
    int number = 0;
    if (absl::SimpleAtoi(line, &number)) {
      frame = number;
      if (frame % 2 == 1) out.push_back(absl::StrCat((frame + 1) / 2));
      continue;
    }
    if (frame == 0 || frame % 2 == 1) out.push_back(line);
  }
  return absl::StrJoin(out, "\n");
}

// The text of an AMC cut after its frame `frames` (the header kept).
inline std::string AmcFirstFrames(const std::string& text, int frames) {
  std::vector<std::string> lines = absl::StrSplit(text, '\n');
  std::vector<std::string> out;
  for (const std::string& line : lines) {
    int number = 0;
    if (absl::SimpleAtoi(line, &number) && number > frames) break;
    out.push_back(line);
  }
  return absl::StrJoin(out, "\n");
}

// A Vicon-style folder with two skeletons: subject 16 as "Justin.ASF" with
// takes "Justin.Walk<trial>.AMC" for the `walks` trials, and subject 14 as
// "rory.asf" with "Rory.Sit<trial>.amc" (case mixed on purpose).
inline std::string MakeViconCorpus(const std::string& dir,
                                   const std::vector<std::string>& walks) {
  std::filesystem::create_directories(dir);
  CopyAs(DataPath("16/16.asf"), dir + "/Justin.ASF");
  for (const std::string& t : walks) {
    CopyAs(DataPath("16/16_" + t + ".amc"), dir + "/Justin.Walk" + t + ".AMC");
  }
  CopyAs(DataPath("14/14.asf"), dir + "/rory.asf");
  CopyAs(DataPath("14/14_27.amc"), dir + "/Rory.Sit27.amc");
  return dir;
}

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_COMMON_IO_MOCAP_CORPUS_H_
