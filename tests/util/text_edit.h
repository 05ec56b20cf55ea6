// Edits of small text fixtures for reader tests: replace one occurrence,
// keep the first lines, change line endings. Failures to find what a test
// means to edit are test failures, not silent no-ops.
#ifndef MOTIONGRAPH_TESTS_UTIL_TEXT_EDIT_H_
#define MOTIONGRAPH_TESTS_UTIL_TEXT_EDIT_H_

#include <gtest/gtest.h>

#include <cstddef>
#include <initializer_list>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace motiongraph::testing {

// `text` with its single occurrence of `from` replaced by `to`.
inline std::string Replace(absl::string_view text, absl::string_view from,
                           absl::string_view to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, absl::string_view::npos) << "fixture lacks '" << from << "'";
  if (at == absl::string_view::npos) return std::string(text);
  EXPECT_EQ(text.find(from, at + 1), absl::string_view::npos)
      << "'" << from << "' twice";
  return absl::StrCat(text.substr(0, at), to, text.substr(at + from.size()));
}

// The first `n` lines of `text`, each with its LF.
inline std::string FirstLines(absl::string_view text, int n) {
  std::size_t end = 0;
  for (int i = 0; i < n && end != absl::string_view::npos; ++i)
    end = text.find('\n', end) + 1;
  return std::string(text.substr(0, end));
}

// Line i (from 0) of an LF text ends in ends[i % ends.size()].
inline std::string WithLineEnds(absl::string_view text,
                                std::initializer_list<absl::string_view> ends) {
  std::string out;
  std::size_t i = 0;
  for (char c : text) {
    if (c == '\n') {
      absl::StrAppend(&out, *(ends.begin() + (i++ % ends.size())));
    } else {
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_UTIL_TEXT_EDIT_H_
