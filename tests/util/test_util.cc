// Shared test helpers.
#include "tests/util/test_util.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>

#ifndef MOTIONGRAPH_TEST_DATA_DIR
#error "MOTIONGRAPH_TEST_DATA_DIR must point at tests/data"
#endif

namespace motiongraph::testing {

std::string FixturePath(const std::string& name) {
  return std::string(MOTIONGRAPH_TEST_DATA_DIR) + "/" + name;
}

namespace {

// This process's directory of temporary test files, and who made it.
std::filesystem::path run_dir;
pid_t run_dir_owner = 0;

// At exit, removes the process's temporary files (a full test run makes
// about 1,500 processes and left ~50 GB in /tmp before), unless a test failed
// or MOTIONGRAPH_KEEP_TEST_FILES is set (to anything but 0): then they stay
// for a look, and the directory is named. A forked child that exits does not
// touch them.
void RemoveRunDir() {
  if (run_dir.empty() || ::getpid() != run_dir_owner) return;
  const char* keep = std::getenv("MOTIONGRAPH_KEEP_TEST_FILES");
  const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
  if ((keep != nullptr && keep[0] != '\0' && std::string(keep) != "0") ||
      unit->Failed()) {
    std::fprintf(stderr, "test files kept in %s\n", run_dir.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(run_dir, ec);
}

}  // namespace

std::string MakeTempDir(const std::string& name) {
  const char* base = std::getenv("TEST_TMPDIR");
  const std::filesystem::path root =
      std::filesystem::path(base && base[0] ? base : "/tmp") /
      ("motiongraph_test_" + std::to_string(::getpid()));
  static std::once_flag once;
  std::call_once(once, [&] {
    run_dir = root;
    run_dir_owner = ::getpid();
    std::atexit(RemoveRunDir);
  });
  const std::filesystem::path dir = root / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace motiongraph::testing
