// Client helpers for the integration tests.
#include "tests/server/test_client.h"

#include <grpcpp/generic/generic_stub.h>

#include <numbers>
#include <thread>

#include "absl/strings/str_cat.h"
#include "common/synthesis/path_io.h"

namespace motiongraph::testing {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address,
                                           const std::string& ca_pem) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  if (ca_pem.empty()) {
    return grpc::CreateCustomChannel(address,
                                     grpc::InsecureChannelCredentials(), args);
  }
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ca_pem;
  args.SetSslTargetNameOverride("localhost");
  return grpc::CreateCustomChannel(address, grpc::SslCredentials(ssl), args);
}

std::unique_ptr<Stub> MakeStub(const std::shared_ptr<grpc::Channel>& channel) {
  return v1::MotionGraphService::NewStub(channel);
}

std::unique_ptr<grpc::ClientContext> MakeContext(
    std::chrono::milliseconds deadline, const std::string& token) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + deadline);
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
  return context;
}

int HealthStatus(const std::shared_ptr<grpc::Channel>& channel,
                 const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(2));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status s = stub->Check(&context, request, &response);
  if (!s.ok()) return -static_cast<int>(s.error_code());
  return response.status();
}

StreamResult ReadStream(
    std::unique_ptr<grpc::ClientReader<v1::SynthesizeResponse>> reader,
    grpc::ClientContext& context, const ChunkHook& on_chunk) {
  StreamResult r;
  const auto t0 = std::chrono::steady_clock::now();
  v1::SynthesizeResponse message;
  bool reading = true;
  while (reading && reader->Read(&message)) {
    switch (message.kind_case()) {
      case v1::SynthesizeResponse::kHeader:
        if (r.header || !r.chunks.empty() || r.summary) {
          r.errors.push_back("header not first");
        }
        r.header = message.header();
        break;
      case v1::SynthesizeResponse::kChunk:
        if (!r.header || r.summary) r.errors.push_back("chunk out of place");
        if (message.chunk().first_frame() != r.frames) {
          r.errors.push_back(absl::StrCat("chunk starts at frame ",
                                          message.chunk().first_frame(),
                                          ", expected ", r.frames));
        }
        if (!r.chunks.empty() && r.chunks.back().final()) {
          r.errors.push_back("chunk after the final chunk");
        }
        r.frames += message.chunk().frames_size();
        r.chunks.push_back(message.chunk());
        r.chunk_arrival_s.push_back(SecondsSince(t0));
        if (on_chunk && !on_chunk(context, r)) {
          context.TryCancel();
          reading = false;
        }
        break;
      case v1::SynthesizeResponse::kSummary:
        if (r.summary) r.errors.push_back("two summaries");
        r.summary = message.summary();
        r.summary_arrival_s = SecondsSince(t0);
        break;
      default:
        r.errors.push_back("empty message");
    }
  }
  if (!reading) {
    while (reader->Read(&message)) {
    }
  }
  r.status = reader->Finish();
  return r;
}

StreamResult Synthesize(Stub& stub, const v1::SynthesizeRequest& request,
                        std::chrono::milliseconds deadline,
                        const ChunkHook& on_chunk) {
  auto context = MakeContext(deadline);
  return ReadStream(stub.Synthesize(context.get(), request), *context,
                    on_chunk);
}

StreamResult RandomWalk(Stub& stub, const v1::RandomWalkRequest& request,
                        std::chrono::milliseconds deadline) {
  auto context = MakeContext(deadline);
  return ReadStream(stub.RandomWalk(context.get(), request), *context);
}

v1::SynthesizeRequest PathRequest(
    const std::vector<std::pair<double, double>>& points,
    const std::string& graph) {
  v1::SynthesizeRequest request;
  request.set_graph(graph);
  for (const auto& [x, z] : points) {
    v1::FloorPoint* p = request.add_path();
    p->set_x_m(x);
    p->set_z_m(z);
  }
  return request;
}

namespace {
v1::SynthesizeRequest FromPoints(const std::vector<glm::dvec2>& points,
                                 const std::string& graph) {
  std::vector<std::pair<double, double>> xz;
  for (const glm::dvec2& p : points) xz.emplace_back(p.x, p.y);
  return PathRequest(xz, graph);
}
}  // namespace

v1::SynthesizeRequest LineRequest(double length_m, const std::string& graph) {
  return FromPoints(LinePath(length_m), graph);
}

v1::SynthesizeRequest SlowSearchRequest(const std::string& graph) {
  v1::SynthesizeRequest r = ZigzagRequest(2.0, 50, std::numbers::pi / 2, graph);
  r.mutable_search()->set_horizon_s(4);
  return r;
}

v1::SynthesizeRequest CircleRequest(double radius_m, const std::string& graph) {
  return FromPoints(CirclePath(radius_m), graph);
}

v1::SynthesizeRequest ZigzagRequest(double leg_m, int legs, double angle_rad,
                                    const std::string& graph) {
  return FromPoints(ZigzagPath(leg_m, legs, angle_rad), graph);
}

v1::GetServerStatsResponse Stats(Stub& stub, const std::string& token) {
  auto context = MakeContext(std::chrono::seconds(5), token);
  v1::GetServerStatsResponse response;
  (void)stub.GetServerStats(context.get(), {}, &response);
  return response;
}

std::int64_t CountOf(const v1::GetServerStatsResponse& stats,
                     const std::string& method, const std::string& code) {
  for (const v1::MethodCount& c : stats.counts()) {
    if (c.method() == method && c.code() == code) return c.count();
  }
  return 0;
}

RawCallResult RawCall(const std::shared_ptr<grpc::Channel>& channel,
                      const std::string& method, const std::string& request,
                      std::chrono::milliseconds deadline,
                      const std::string& token) {
  RawCallResult r;
  grpc::GenericStub stub(channel);
  auto context = MakeContext(deadline, token);
  grpc::CompletionQueue cq;
  auto call = stub.PrepareCall(context.get(), method, &cq);
  // One operation at a time: start, write, close, reads, finish.
  auto wait = [&cq] {
    void* tag = nullptr;
    bool ok = false;
    if (!cq.Next(&tag, &ok)) return false;
    return ok;
  };
  call->StartCall(nullptr);
  bool open = wait();
  if (open) {
    const grpc::Slice slice(request);
    call->Write(grpc::ByteBuffer(&slice, 1), nullptr);
    open = wait();
  }
  if (open) {
    call->WritesDone(nullptr);
    open = wait();
  }
  while (open) {
    grpc::ByteBuffer response;
    call->Read(&response, nullptr);
    if (!wait()) break;
    std::vector<grpc::Slice> slices;
    (void)response.Dump(&slices);
    std::string bytes;
    for (const grpc::Slice& s : slices) {
      bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
    }
    r.responses.push_back(std::move(bytes));
  }
  call->Finish(&r.status, nullptr);
  (void)wait();
  cq.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (cq.Next(&tag, &ok)) {
  }
  return r;
}

RawCallResult ReflectionListServices(
    const std::shared_ptr<grpc::Channel>& channel, const std::string& token) {
  // ServerReflectionRequest{list_services: ""}: field 7, length-delimited.
  return RawCall(channel,
                 "/grpc.reflection.v1alpha.ServerReflection/"
                 "ServerReflectionInfo",
                 std::string("\x3a\x00", 2), std::chrono::seconds(10), token);
}

std::unique_ptr<Stub> MakeSmallWindowStub(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  return MakeStub(grpc::CreateCustomChannel(
      address, grpc::InsecureChannelCredentials(), args));
}

double WaitForNoActiveStreams(Stub& stub, std::chrono::milliseconds timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < timeout) {
    if (Stats(stub).active_streams() == 0) return SecondsSince(t0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return -1;
}

}  // namespace motiongraph::testing
