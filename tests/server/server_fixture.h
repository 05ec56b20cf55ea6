// Fixture: one motiongraph-server process per test serving the test graph.
#ifndef MOTIONGRAPH_TESTS_SERVER_SERVER_FIXTURE_H_
#define MOTIONGRAPH_TESTS_SERVER_SERVER_FIXTURE_H_

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tests/server/server_process.h"
#include "tests/server/test_client.h"

namespace motiongraph::testing {

class ServerTest : public ::testing::Test {
 protected:
  // Starts the server with TestGraphArgs() plus `extra` flags and waits for
  // SERVING.
  void StartServer(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = TestGraphArgs();
    args.insert(args.end(), extra.begin(), extra.end());
    auto server = ServerProcess::Start(args);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ = MakeChannel(server_->address());
    stub_ = MakeStub(channel_);
  }

  void TearDown() override {
    if (HasFailure() && server_ != nullptr) {
      std::cerr << "--- server log ---\n" << server_->Log();
    }
  }

  std::unique_ptr<ServerProcess> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<Stub> stub_;
};

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_SERVER_SERVER_FIXTURE_H_
