// Shared test helpers.
#include "tests/util/test_util.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#ifndef MOTIONGRAPH_TEST_DATA_DIR
#error "MOTIONGRAPH_TEST_DATA_DIR must point at tests/data"
#endif

namespace motiongraph::testing {

std::string FixturePath(const std::string& name) {
  return std::string(MOTIONGRAPH_TEST_DATA_DIR) + "/" + name;
}

std::string MakeTempDir(const std::string& name) {
  const char* base = std::getenv("TEST_TMPDIR");
  std::filesystem::path dir =
      std::filesystem::path(base && base[0] ? base : "/tmp") /
      ("motiongraph_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace motiongraph::testing
