// Small helpers of the app state: names and notices.
#include "client/app_state.h"

#include <utility>

namespace motiongraph::client {

const char* ConnectionStatusName(ConnectionStatus status) {
  switch (status) {
    case ConnectionStatus::kDisconnected:
      return "disconnected";
    case ConnectionStatus::kConnecting:
      return "connecting";
    case ConnectionStatus::kConnected:
      return "connected";
    case ConnectionStatus::kUnreachable:
      return "unreachable";
    case ConnectionStatus::kRejected:
      return "rejected";
  }
  return "?";
}

void PostNotice(AppState& state, NoticeLevel level, std::string text) {
  constexpr std::size_t kMaxNotices = 5;
  state.notices.push_back({level, std::move(text), state.now_s});
  while (state.notices.size() > kMaxNotices) state.notices.pop_front();
}

}  // namespace motiongraph::client
