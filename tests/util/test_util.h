// Shared test helpers: status assertions, vector/quaternion comparisons, data
// paths.
#ifndef MOTIONGRAPH_TESTS_UTIL_TEST_UTIL_H_
#define MOTIONGRAPH_TESTS_UTIL_TEST_UTIL_H_

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/io/mocap_loader.h"

#define MG_TEST_CONCAT_INNER_(a, b) a##b
#define MG_TEST_CONCAT_(a, b) MG_TEST_CONCAT_INNER_(a, b)

#define ASSERT_OK(expr)                                                  \
  do {                                                                   \
    const ::absl::Status mg_s_ = ::motiongraph::testing::ToStatus(expr); \
    ASSERT_TRUE(mg_s_.ok()) << mg_s_.ToString();                         \
  } while (false)

#define EXPECT_OK(expr)                                                  \
  do {                                                                   \
    const ::absl::Status mg_s_ = ::motiongraph::testing::ToStatus(expr); \
    EXPECT_TRUE(mg_s_.ok()) << mg_s_.ToString();                         \
  } while (false)

#define ASSERT_OK_AND_ASSIGN_IMPL_(tmp, lhs, expr)  \
  auto tmp = (expr);                                \
  ASSERT_TRUE(tmp.ok()) << tmp.status().ToString(); \
  lhs = std::move(tmp).value()

#define ASSERT_OK_AND_ASSIGN(lhs, expr) \
  ASSERT_OK_AND_ASSIGN_IMPL_(MG_TEST_CONCAT_(mg_test_or_, __LINE__), lhs, expr)

// Status code and a fragment of the message.
#define EXPECT_STATUS(expr, expected_code, fragment)                          \
  do {                                                                        \
    const ::absl::Status mg_s_ = ::motiongraph::testing::ToStatus(expr);      \
    EXPECT_EQ(mg_s_.code(), expected_code) << mg_s_.ToString();               \
    EXPECT_THAT(std::string(mg_s_.message()), ::testing::HasSubstr(fragment)) \
        << mg_s_.ToString();                                                  \
  } while (false)

#define EXPECT_VEC3_NEAR(a, b, tol)                                         \
  do {                                                                      \
    const glm::vec3 mg_a_ = (a), mg_b_ = (b);                               \
    EXPECT_LE(glm::length(mg_a_ - mg_b_), (tol))                            \
        << "(" << mg_a_.x << ", " << mg_a_.y << ", " << mg_a_.z << ") vs (" \
        << mg_b_.x << ", " << mg_b_.y << ", " << mg_b_.z << ")";            \
  } while (false)

// Angle in radians between two rotations (q and -q are the same rotation) at
// most `tol`.
#define EXPECT_QUAT_NEAR(a, b, tol)                                       \
  do {                                                                    \
    const glm::dquat mg_a_ = glm::dquat(a), mg_b_ = glm::dquat(b);        \
    EXPECT_LE(::motiongraph::testing::RotationAngle(mg_a_, mg_b_), (tol)) \
        << "(" << mg_a_.w << ", " << mg_a_.x << ", " << mg_a_.y << ", "   \
        << mg_a_.z << ") vs (" << mg_b_.w << ", " << mg_b_.x << ", "      \
        << mg_b_.y << ", " << mg_b_.z << ")";                             \
  } while (false)

namespace motiongraph::testing {

inline absl::Status ToStatus(const absl::Status& s) { return s; }

// Angle of the rotation taking a to b, in radians, well conditioned near zero.
inline double RotationAngle(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat d = glm::conjugate(glm::normalize(a)) * glm::normalize(b);
  const double v = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  return 2.0 * std::atan2(v, std::abs(d.w));
}
template <typename T>
absl::Status ToStatus(const absl::StatusOr<T>& s) {
  return s.status();
}

// The real mocap directory (MOTIONGRAPH_DATA or the build default). Tests that
// need it fail, never skip, when it is missing.
inline std::string DataDir() { return MocapDataDirectory(); }
inline std::string DataPath(const std::string& relative) {
  return DataDir() + "/" + relative;
}

// tests/data in the source tree.
std::string FixturePath(const std::string& name);

// A fresh empty directory under the test temp dir ($TEST_TMPDIR or /tmp, in
// motiongraph_test_<pid>/). The process's directory is removed when it exits,
// unless a test failed or MOTIONGRAPH_KEEP_TEST_FILES is set.
std::string MakeTempDir(const std::string& name);

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_UTIL_TEST_UTIL_H_
