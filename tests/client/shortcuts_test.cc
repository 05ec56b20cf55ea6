// The key table: every action has a key, and no key does two things.
#include "client/shortcuts.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>

namespace motiongraph::client {
namespace {

TEST(ShortcutsTest, EveryActionHasAKey) {
  for (int a = 0; a <= static_cast<int>(Action::kQuit); ++a) {
    EXPECT_STRNE(ShortcutLabel(static_cast<Action>(a)), "") << "action " << a;
  }
}

TEST(ShortcutsTest, NoKeyIsBoundTwice) {
  std::set<std::pair<int, int>> seen;
  for (const Shortcut& s : Shortcuts()) {
    EXPECT_TRUE(seen.insert({s.key, s.mods}).second)
        << s.keys << " is bound twice";
    EXPECT_STRNE(s.what, "") << s.keys;
  }
}

}  // namespace
}  // namespace motiongraph::client
