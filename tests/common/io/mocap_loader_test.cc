// Discovering and pairing mocap files; glob filters.
#include "common/io/mocap_loader.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "absl/strings/match.h"
#include "common/base/file_io.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

TEST(GlobMatchTest, Patterns) {
  EXPECT_TRUE(GlobMatch("16_*", "16_15"));
  EXPECT_FALSE(GlobMatch("16_*", "14_21"));
  EXPECT_TRUE(GlobMatch("16_1?", "16_15"));
  EXPECT_FALSE(GlobMatch("16_1?", "16_1"));
  EXPECT_TRUE(GlobMatch("16_[12]5", "16_25"));
  EXPECT_FALSE(GlobMatch("16_[!12]5", "16_25"));
  EXPECT_TRUE(GlobMatch("16_0[1-3]", "16_02"));
  EXPECT_TRUE(GlobMatch("14_*,16_15", "16_15"));
  EXPECT_TRUE(GlobMatch("*", ""));
  EXPECT_TRUE(GlobMatch("a*b*c", "axxbyyc"));
  EXPECT_FALSE(GlobMatch("a*b*c", "axxbyy"));
}

TEST(GlobMatchTest, AnUnclosedSetIsAnErrorNamingWhere) {
  EXPECT_OK(CheckGlob("16_1[1-9]"));
  EXPECT_OK(CheckGlob("16_[]x]5"));  // ']' first in a set is a member.
  EXPECT_OK(CheckGlob("16_\\[1"));   // An escaped '[' is a literal.
  EXPECT_OK(CheckGlob("16_[12]5,14_0[1-3]"));
  // A comma ends an alternative, inside a set too.
  EXPECT_EQ(CheckGlob("16_[1,2]5").code(), absl::StatusCode::kInvalidArgument);
  const absl::Status s = CheckGlob("16_1[1-9");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()),
              ::testing::HasSubstr("'[' at character 5 has no closing ']'"));
  // The loader refuses it rather than reading it as '16_1[1-9]'.
  MocapLoadOptions o;
  o.clip_glob = "16_1[1-9";
  const std::vector<std::string> paths = {testing::DataDir() + "/16"};
  EXPECT_EQ(LoadMocap(paths, o).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(GlobMatchTest, NamesWithCommasAndEscapes) {
  // A name that equals the whole glob matches, commas and all; '\,' is a
  // literal comma inside one alternative; '\*' a literal star.
  EXPECT_TRUE(GlobMatch("walk, fast", "walk, fast"));
  EXPECT_TRUE(GlobMatch("walk\\, f*", "walk, fast"));
  EXPECT_TRUE(GlobMatch("run*,walk\\, f*", "walk, fast"));
  EXPECT_FALSE(GlobMatch("walk\\, f*", "walk"));
  EXPECT_TRUE(GlobMatch("a\\*b", "a*b"));
  EXPECT_FALSE(GlobMatch("a\\*b", "axb"));
}

TEST(MocapLoaderTest, ClipNamesWithCommasCanBeSelected) {
  const std::string dir = testing::MakeTempDir("commas");
  std::filesystem::copy_file(testing::DataPath("16/16.asf"), dir + "/16.asf");
  std::filesystem::copy_file(testing::DataPath("16/16_35.amc"),
                             dir + "/16_run, fast.amc");
  std::filesystem::copy_file(testing::DataPath("16/16_36.amc"),
                             dir + "/16_run.amc");
  MocapLoadOptions o;
  o.clip_glob = "16_run, fast";
  std::vector<std::string> paths{dir};
  ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths, o));
  ASSERT_EQ(m.clips.size(), 1u);
  EXPECT_EQ(m.clips[0].clip.name, "16_run, fast");
  o.clip_glob = "16_run\\, f*";
  ASSERT_OK_AND_ASSIGN(MocapCollection escaped, LoadMocap(paths, o));
  ASSERT_EQ(escaped.clips.size(), 1u);
  o.clip_glob = "16_run,16_run\\, fast";
  ASSERT_OK_AND_ASSIGN(MocapCollection both, LoadMocap(paths, o));
  EXPECT_EQ(both.clips.size(), 2u);
}

TEST(MocapLoaderTest, AGlobMatchingNothingSaysSoForBvhAndAmcAlike) {
  MocapLoadOptions o;
  o.clip_glob = "nothing*";
  std::vector<std::string> amc{testing::DataPath("16")};
  std::vector<std::string> bvh{testing::DataPath("bvh")};
  EXPECT_STATUS(LoadMocap(amc, o), absl::StatusCode::kNotFound,
                "match 'nothing*' (58 there: 16_01, 16_02");
  EXPECT_STATUS(LoadMocap(bvh, o), absl::StatusCode::kNotFound,
                "match 'nothing*' (2 there: 16_15, walk)");
}

TEST(MocapLoaderTest, PairsAmcWithSubjectAsfAndFilters) {
  MocapLoadOptions o;
  o.clip_glob = "16_1[5-6]";
  std::vector<std::string> paths{testing::DataPath("16")};
  ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths, o));
  ASSERT_EQ(m.clips.size(), 2u);
  EXPECT_EQ(m.clips[0].clip.name, "16_15");
  EXPECT_EQ(m.clips[1].clip.name, "16_16");
  ASSERT_EQ(m.skeletons.size(), 1u);
  EXPECT_EQ(m.skeletons[0].skeleton->name(), "16");
}

TEST(MocapLoaderTest, SingleAmcFindsItsSkeletonAndUpperCaseExtensions) {
  const std::string dir = testing::MakeTempDir("upper");
  std::filesystem::copy_file(testing::DataPath("16/16.asf"), dir + "/16.ASF");
  std::filesystem::copy_file(testing::DataPath("16/16_35.amc"),
                             dir + "/16_35.AMC");
  std::vector<std::string> paths{dir + "/16_35.AMC"};
  ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths));
  ASSERT_EQ(m.clips.size(), 1u);
  EXPECT_EQ(m.clips[0].clip.num_frames(), 162);
}

TEST(MocapLoaderTest, ClearErrors) {
  std::vector<std::string> missing{"/nonexistent/mocap"};
  EXPECT_STATUS(LoadMocap(missing), absl::StatusCode::kNotFound,
                "/nonexistent/mocap");
  const std::string dir = testing::MakeTempDir("orphan");
  std::filesystem::copy_file(testing::DataPath("16/16_35.amc"),
                             dir + "/16_35.amc");
  std::vector<std::string> orphan{dir};
  EXPECT_STATUS(LoadMocap(orphan), absl::StatusCode::kNotFound,
                "expected 16_35.asf or 16.asf in");
  const std::string empty = testing::MakeTempDir("empty");
  std::vector<std::string> none{empty};
  EXPECT_STATUS(LoadMocap(none), absl::StatusCode::kInvalidArgument,
                "no ASF, AMC or BVH files found in " + empty);
  std::vector<std::string> readme{testing::DataPath("README.md")};
  EXPECT_STATUS(LoadMocap(readme), absl::StatusCode::kInvalidArgument,
                "unknown mocap file type");
}

// One truncated take in a folder: the error names it by its path in the
// folder and its line, and says how to read the rest; --skip-unreadable reads
// the rest and names the file it left out.
TEST(MocapLoaderTest, AnUnreadableTakeIsNamedByPathOrLeftOutOnRequest) {
  const std::string dir = testing::MakeTempDir("truncated");
  std::filesystem::create_directories(dir + "/session");
  std::filesystem::copy_file(testing::DataPath("16/16.asf"),
                             dir + "/session/16.asf");
  std::filesystem::copy_file(testing::DataPath("16/16_35.amc"),
                             dir + "/session/16_35.amc");
  ASSERT_OK_AND_ASSIGN(std::string text,
                       ReadFile(testing::DataPath("16/16_36.amc")));
  // Cut inside a frame's line: the last bone has too few values.
  const std::size_t cut = text.find("upperback", text.size() / 2) + 14;
  std::ofstream(dir + "/session/16_36.amc") << text.substr(0, cut);
  std::vector<std::string> paths{dir};
  EXPECT_STATUS(LoadMocap(paths), absl::StatusCode::kInvalidArgument,
                dir + "/session/16_36.amc:");
  EXPECT_STATUS(LoadMocap(paths), absl::StatusCode::kInvalidArgument,
                "--skip-unreadable");
  MocapLoadOptions o;
  o.skip_unreadable = true;
  ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths, o));
  ASSERT_EQ(m.clips.size(), 1u);
  EXPECT_EQ(m.clips[0].clip.name, "16_35");
  ASSERT_EQ(m.skipped.size(), 1u);
  EXPECT_THAT(m.skipped[0], ::testing::StartsWith(dir + "/session/16_36.amc:"));
  bool warned = false;
  for (const std::string& w : m.warnings)
    warned |= absl::StrContains(w, "16_36.amc") &&
              absl::StrContains(w, "cannot be read");
  EXPECT_TRUE(warned);
  // Nothing readable is still an error, naming the first file's problem.
  std::filesystem::remove(dir + "/session/16_35.amc");
  EXPECT_STATUS(LoadMocap(paths, o), absl::StatusCode::kInvalidArgument,
                "none of the 1 motion files could be read");
}

TEST(FileIoTest, DirectoryMissingAndUnreadable) {
  EXPECT_STATUS(ReadFile(testing::DataDir()),
                absl::StatusCode::kFailedPrecondition, "is a directory");
  EXPECT_STATUS(ReadFile("/nonexistent.amc"), absl::StatusCode::kNotFound,
                "/nonexistent.amc");
  const std::string dir = testing::MakeTempDir("io");
  const std::string big = dir + "/big.amc";
  { std::ofstream(big) << std::string(1000, 'x'); }
  EXPECT_STATUS(ReadFile(big, 100), absl::StatusCode::kResourceExhausted,
                "over the limit");
  // A FIFO with no writer: refused at once, not waited on.
  const std::string fifo = dir + "/pipe.amc";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_STATUS(ReadFile(fifo), absl::StatusCode::kFailedPrecondition,
                "not a regular file");
  if (::geteuid() != 0) {  // root reads anything; the permission case only
                           // means something otherwise.
    std::filesystem::permissions(big, std::filesystem::perms::none);
    EXPECT_STATUS(ReadFile(big), absl::StatusCode::kPermissionDenied,
                  "big.amc");
  }
  ASSERT_OK(WriteFileAtomically(dir + "/out.txt", "hello"));
  ASSERT_OK_AND_ASSIGN(std::string back, ReadFile(dir + "/out.txt"));
  EXPECT_EQ(back, "hello");
}

}  // namespace
}  // namespace motiongraph
