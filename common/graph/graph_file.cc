// Graph file serialisation with bounds-checked parsing.
#include "common/graph/graph_file.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "common/base/binary_io.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"

namespace motiongraph {
namespace {

static_assert(std::endian::native == std::endian::little,
              "graph files are little-endian");

constexpr char kMagic[8] = {'M', 'G', 'R', 'A', 'P', 'H', '\r', '\n'};
constexpr std::uint64_t kMaxPayload = 8ull << 30;
constexpr std::uint32_t kMaxCount = BinaryReader::kMaxCount;

// Smallest on-disk size of each counted record (a string is its u32 length
// plus its bytes, a vector its u32 count plus its elements): what the loader
// checks a count against before it allocates.
constexpr std::size_t kMinStringBytes = 4;
constexpr std::size_t kMinJointBytes =
    kMinStringBytes + 4 + sizeof(glm::vec3) + sizeof(glm::quat) + 1 + 4;
constexpr std::size_t kMinClipBytes = kMinStringBytes + 3 * 4;
constexpr std::size_t kTransitionBytes = 2 * 4 + 5 * 8 + 4;
constexpr std::size_t kEdgeBytes = 1 + 6 * 4 + sizeof(glm::vec2) + 4;
// Stored angles (edge headings, transition alignments) are sums of two
// angles in (-π, π]; the loader refuses anything beyond 4π.
constexpr double kMaxStoredAngleRad = 4 * 3.14159265358979323846;

using Writer = BinaryWriter;

// The graph file's reader: errors say "graph file".
class Reader : public BinaryReader {
 public:
  Reader(absl::string_view data, absl::string_view label)
      : BinaryReader(data, label, "graph file") {}
};

void WriteSkeleton(Writer& w, const Skeleton& s) {
  w.Str(s.name());
  w.Pod<std::uint8_t>(static_cast<std::uint8_t>(s.source().format));
  w.Pod<double>(s.source().metres_per_unit);
  w.Pod<std::uint8_t>(s.source().angles_in_degrees ? 1 : 0);
  w.Str(s.source().path);
  w.Pod<std::uint32_t>(static_cast<std::uint32_t>(s.num_joints()));
  for (int j = 0; j < s.num_joints(); ++j) {
    w.Str(s.names()[j]);
    w.Pod<std::int32_t>(s.parents()[j]);
    w.Pod(s.offsets()[j]);
    w.Pod(s.axes()[j]);
    w.Pod<std::uint8_t>(s.is_end_site()[j]);
    std::vector<Channel> ch(s.channels(j).begin(), s.channels(j).end());
    w.Vec(ch);
  }
}

absl::StatusOr<std::shared_ptr<const Skeleton>> ReadSkeleton(
    Reader& r, absl::string_view label) {
  std::string name, path;
  std::uint8_t format = 0, degrees = 0;
  double mpu = 0;
  MG_RETURN_IF_ERROR(r.Str(&name));
  MG_RETURN_IF_ERROR(r.Pod(&format));
  MG_RETURN_IF_ERROR(r.Pod(&mpu));
  MG_RETURN_IF_ERROR(r.Pod(&degrees));
  MG_RETURN_IF_ERROR(r.Str(&path));
  if (format > 2 || !(mpu > 0)) return r.Corrupt("bad skeleton source");
  std::uint32_t n = 0;
  MG_RETURN_IF_ERROR(
      r.Count(&n, Skeleton::kMaxJoints, kMinJointBytes, "skeleton joints"));
  SkeletonBuilder b(std::string(label) + " (skeleton)");
  b.set_name(name);
  b.set_source(SkeletonSource{static_cast<SourceFormat>(format), mpu,
                              degrees != 0, path});
  std::vector<std::string> names;
  for (std::uint32_t j = 0; j < n; ++j) {
    JointSpec spec;
    std::int32_t parent = 0;
    std::uint8_t end_site = 0;
    MG_RETURN_IF_ERROR(r.Str(&spec.name));
    MG_RETURN_IF_ERROR(r.Pod(&parent));
    MG_RETURN_IF_ERROR(r.Pod(&spec.offset_m));
    MG_RETURN_IF_ERROR(r.Pod(&spec.axis));
    MG_RETURN_IF_ERROR(r.Pod(&end_site));
    MG_RETURN_IF_ERROR(r.Vec(&spec.channels));
    if (parent >= static_cast<std::int32_t>(j) || (j == 0) != (parent < 0) ||
        parent < -1) {
      return r.Corrupt("joints are not in depth-first order");
    }
    for (const Channel& c : spec.channels) {
      if (static_cast<int>(c.kind) > 1 || static_cast<int>(c.axis) > 2)
        return r.Corrupt("bad channel");
    }
    // Found by graph_fuzzer: an end site (a leaf marker, no motion) with
    // channels was accepted, and its channels then had no values.
    if (end_site > 1) {
      return r.Corrupt(absl::StrCat("joint ", j, " '", spec.name,
                                    "' has end-site flag ", end_site));
    }
    if (end_site == 1 && !spec.channels.empty()) {
      return r.Corrupt(absl::StrCat("joint ", j, " '", spec.name,
                                    "' is an end site with channels"));
    }
    spec.parent = parent < 0 ? "" : names[parent];
    spec.end_site = end_site != 0;
    names.push_back(spec.name);
    b.AddJoint(std::move(spec));
  }
  absl::StatusOr<BuiltSkeleton> built = b.Build();
  if (!built.ok()) return r.Corrupt(built.status().message());
  for (std::uint32_t j = 0; j < n; ++j) {
    if (built->spec_to_joint[j] != static_cast<int>(j))
      return r.Corrupt("joint order changed");
  }
  return std::make_shared<const Skeleton>(std::move(built->skeleton));
}

// Foot contacts (version 2): parameters, points, then one flag byte per
// database frame and point.
void WriteFootContacts(Writer& w, const FootContactTable& t) {
  const FootContactParams& o = t.params;
  for (double v :
       {o.speed_window_s, o.enter_speed_m_s, o.exit_speed_m_s,
        o.ankle_enter_height_m, o.ankle_exit_height_m, o.toe_enter_height_m,
        o.toe_exit_height_m, o.floor_percentile, o.min_gap_s, o.min_plant_s}) {
    w.Pod<double>(v);
  }
  w.Pod<std::uint32_t>(static_cast<std::uint32_t>(t.points.size()));
  for (const ContactPoint& p : t.points) {
    w.Pod<std::int32_t>(p.joint);
    w.Pod<std::uint8_t>(static_cast<std::uint8_t>(p.kind));
    w.Pod<std::int32_t>(p.leg);
  }
  w.Pod<std::int32_t>(t.num_frames);
  w.Vec(t.flags);
}

// Reads what WriteFootContacts wrote; MotionGraph::FromParts checks it against
// the skeleton and the database.
absl::Status ReadFootContacts(Reader& r, FootContactTable* t) {
  FootContactParams& o = t->params;
  for (double* v : {&o.speed_window_s, &o.enter_speed_m_s, &o.exit_speed_m_s,
                    &o.ankle_enter_height_m, &o.ankle_exit_height_m,
                    &o.toe_enter_height_m, &o.toe_exit_height_m,
                    &o.floor_percentile, &o.min_gap_s, &o.min_plant_s}) {
    MG_RETURN_IF_ERROR(r.Pod(v));
  }
  std::uint32_t n = 0;
  // joint, kind, leg.
  constexpr std::size_t kContactPointBytes = 4 + 1 + 4;
  MG_RETURN_IF_ERROR(r.Count(&n, kMaxContactPoints, kContactPointBytes,
                             "foot contact points"));
  t->points.resize(n);
  for (ContactPoint& p : t->points) {
    std::uint8_t kind = 0;
    MG_RETURN_IF_ERROR(r.Pod(&p.joint));
    MG_RETURN_IF_ERROR(r.Pod(&kind));
    MG_RETURN_IF_ERROR(r.Pod(&p.leg));
    if (kind > 1) return r.Corrupt("unknown foot contact kind");
    p.kind = static_cast<ContactKind>(kind);
  }
  MG_RETURN_IF_ERROR(r.Pod(&t->num_frames));
  return r.Vec(&t->flags);
}

// Bridge transitions (version 3): their indices into the transitions,
// ascending.
void WriteBridges(Writer& w, const std::vector<GraphTransition>& transitions) {
  std::vector<std::int32_t> bridges;
  for (std::size_t t = 0; t < transitions.size(); ++t) {
    if (transitions[t].bridge) bridges.push_back(static_cast<std::int32_t>(t));
  }
  w.Vec(bridges);
}

// Reads what WriteBridges wrote and marks those transitions.
absl::Status ReadBridges(Reader& r, std::vector<GraphTransition>& transitions) {
  std::vector<std::int32_t> bridges;
  MG_RETURN_IF_ERROR(r.Vec(&bridges));
  std::int32_t previous = -1;
  for (std::int32_t t : bridges) {
    if (t <= previous || t >= static_cast<std::int32_t>(transitions.size())) {
      return r.Corrupt(absl::StrCat("bridge transition ", t,
                                    " is out of order or not among the ",
                                    transitions.size(), " transitions"));
    }
    transitions[t].bridge = true;
    previous = t;
  }
  return absl::OkStatus();
}

}  // namespace

std::string SerializeGraph(const MotionGraph& graph) {
  const MotionGraph::Parts& p = graph.parts();
  // Header (patched below), payload, checksum: all in one buffer.
  constexpr std::size_t kHeader = sizeof(kMagic) + 4 + 8;
  Writer w;
  w.bytes().reserve(
      kHeader + 256 + p.root_positions.size() * sizeof(glm::vec3) +
      p.local_rotations.size() * sizeof(glm::quat) + p.edges.size() * 48 +
      p.transitions.size() * 56 + p.nodes.size() * 8 + 8 + (64 << 10));
  w.bytes().append(kHeader, '\0');
  w.Str(p.build_info);
  WriteSkeleton(w, *p.skeleton);
  w.Pod<double>(p.frame_rate_hz);
  w.Pod<std::int32_t>(p.window_frames);
  w.Pod<std::int32_t>(p.num_database_frames);
  w.Vec(p.root_positions);
  w.Vec(p.local_rotations);
  w.Pod<std::uint32_t>(static_cast<std::uint32_t>(p.labels.size()));
  for (const std::string& l : p.labels) w.Str(l);
  w.Pod<std::uint32_t>(static_cast<std::uint32_t>(p.clips.size()));
  for (const GraphClip& c : p.clips) {
    w.Str(c.name);
    w.Pod<std::int32_t>(c.label);
    w.Pod<std::int32_t>(c.begin);
    w.Pod<std::int32_t>(c.end);
  }
  w.Pod<std::uint32_t>(static_cast<std::uint32_t>(p.transitions.size()));
  for (const GraphTransition& t : p.transitions) {
    w.Pod<std::int32_t>(t.from_frame);
    w.Pod<std::int32_t>(t.to_frame);
    w.Pod<double>(t.distance);
    w.Pod<double>(t.rms_m);
    w.Pod<double>(t.align.theta_rad);
    w.Pod<double>(t.align.x0_m);
    w.Pod<double>(t.align.z0_m);
    w.Pod<std::int32_t>(t.pool_begin);
  }
  w.Vec(p.nodes);
  w.Pod<std::uint32_t>(static_cast<std::uint32_t>(p.edges.size()));
  for (const GraphEdge& e : p.edges) {
    w.Pod<std::uint8_t>(static_cast<std::uint8_t>(e.kind));
    w.Pod<std::int32_t>(e.from);
    w.Pod<std::int32_t>(e.to);
    w.Pod<std::int32_t>(e.pool_begin);
    w.Pod<std::int32_t>(e.num_frames);
    w.Pod<std::int32_t>(e.clip);
    w.Pod<std::int32_t>(e.transition);
    w.Pod(e.end_root_xz);
    w.Pod<float>(e.end_yaw_rad);
  }
  WriteFootContacts(w, p.foot_contacts);
  WriteBridges(w, p.transitions);
  std::string& file = w.bytes();
  const std::uint64_t payload_size = file.size() - kHeader;
  const std::uint64_t checksum =
      Fnv1a64(absl::string_view(file).substr(kHeader));
  std::memcpy(file.data(), kMagic, sizeof(kMagic));
  std::memcpy(file.data() + sizeof(kMagic), &kGraphFileVersion, 4);
  std::memcpy(file.data() + sizeof(kMagic) + 4, &payload_size, 8);
  w.Pod<std::uint64_t>(checksum);
  return std::move(file);
}

absl::StatusOr<MotionGraph> ParseGraph(absl::string_view bytes,
                                       absl::string_view label) {
  if (bytes.size() < sizeof(kMagic) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(label, ": not a motiongraph graph file (bad magic)"));
  }
  Reader head(bytes.substr(sizeof(kMagic)), label);
  std::uint32_t version = 0;
  std::uint64_t size = 0;
  MG_RETURN_IF_ERROR(head.Pod(&version));
  if (version < kOldestGraphFileVersion || version > kGraphFileVersion) {
    return absl::InvalidArgumentError(
        absl::StrCat(label, ": graph file format version ", version,
                     "; this build reads versions ", kOldestGraphFileVersion,
                     " to ", kGraphFileVersion,
                     version < kOldestGraphFileVersion
                         ? " (the file has no foot contacts): rebuild it with "
                           "`motiongraph build`"
                         : ": rebuild the graph with this build's "
                           "`motiongraph build`"));
  }
  MG_RETURN_IF_ERROR(head.Pod(&size));
  const std::size_t header = sizeof(kMagic) + 4 + 8;
  if (size > kMaxPayload || bytes.size() < header + 8 ||
      bytes.size() - header - 8 != size) {
    return absl::DataLossError(absl::StrCat(
        label, ": graph file is truncated or has trailing ", "bytes (",
        bytes.size(), " bytes for a payload of ", size, ")"));
  }
  const absl::string_view payload = bytes.substr(header, size);
  std::uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + header + size, 8);
  if (checksum != Fnv1a64(payload)) {
    return absl::DataLossError(
        absl::StrCat(label, ": checksum mismatch: the file is corrupt"));
  }
  Reader r(payload, label);
  MotionGraph::Parts p;
  MG_RETURN_IF_ERROR(r.Str(&p.build_info));
  MG_ASSIGN_OR_RETURN(p.skeleton, ReadSkeleton(r, label));
  std::int32_t window = 0, db_frames = 0;
  MG_RETURN_IF_ERROR(r.Pod(&p.frame_rate_hz));
  MG_RETURN_IF_ERROR(r.Pod(&window));
  MG_RETURN_IF_ERROR(r.Pod(&db_frames));
  p.window_frames = window;
  p.num_database_frames = db_frames;
  MG_RETURN_IF_ERROR(r.Vec(&p.root_positions));
  MG_RETURN_IF_ERROR(r.Vec(&p.local_rotations));
  std::uint32_t n = 0;
  MG_RETURN_IF_ERROR(r.Count(&n, 1 << 20, kMinStringBytes, "labels"));
  p.labels.resize(n);
  for (std::string& l : p.labels) MG_RETURN_IF_ERROR(r.Str(&l));
  MG_RETURN_IF_ERROR(r.Count(&n, 1 << 20, kMinClipBytes, "clips"));
  p.clips.resize(n);
  for (GraphClip& c : p.clips) {
    MG_RETURN_IF_ERROR(r.Str(&c.name));
    MG_RETURN_IF_ERROR(r.Pod(&c.label));
    MG_RETURN_IF_ERROR(r.Pod(&c.begin));
    MG_RETURN_IF_ERROR(r.Pod(&c.end));
  }
  MG_RETURN_IF_ERROR(
      r.Count(&n, kMaxCount / 64, kTransitionBytes, "transitions"));
  p.transitions.resize(n);
  for (GraphTransition& t : p.transitions) {
    MG_RETURN_IF_ERROR(r.Pod(&t.from_frame));
    MG_RETURN_IF_ERROR(r.Pod(&t.to_frame));
    MG_RETURN_IF_ERROR(r.Pod(&t.distance));
    MG_RETURN_IF_ERROR(r.Pod(&t.rms_m));
    MG_RETURN_IF_ERROR(r.Pod(&t.align.theta_rad));
    MG_RETURN_IF_ERROR(r.Pod(&t.align.x0_m));
    MG_RETURN_IF_ERROR(r.Pod(&t.align.z0_m));
    MG_RETURN_IF_ERROR(r.Pod(&t.pool_begin));
    if (!std::isfinite(t.align.x0_m) || !std::isfinite(t.align.z0_m) ||
        !(std::fabs(t.align.theta_rad) <= kMaxStoredAngleRad)) {
      return r.Corrupt(absl::StrCat("transition ", &t - p.transitions.data(),
                                    ": alignment is not a finite planar "
                                    "transform"));
    }
  }
  MG_RETURN_IF_ERROR(r.Vec(&p.nodes));
  MG_RETURN_IF_ERROR(r.Count(&n, kMaxCount / 64, kEdgeBytes, "edges"));
  p.edges.resize(n);
  for (GraphEdge& e : p.edges) {
    std::uint8_t kind = 0;
    MG_RETURN_IF_ERROR(r.Pod(&kind));
    if (kind > 1) return r.Corrupt("unknown edge kind");
    e.kind = static_cast<EdgeKind>(kind);
    MG_RETURN_IF_ERROR(r.Pod(&e.from));
    MG_RETURN_IF_ERROR(r.Pod(&e.to));
    MG_RETURN_IF_ERROR(r.Pod(&e.pool_begin));
    MG_RETURN_IF_ERROR(r.Pod(&e.num_frames));
    MG_RETURN_IF_ERROR(r.Pod(&e.clip));
    MG_RETURN_IF_ERROR(r.Pod(&e.transition));
    MG_RETURN_IF_ERROR(r.Pod(&e.end_root_xz));
    MG_RETURN_IF_ERROR(r.Pod(&e.end_yaw_rad));
    // A built graph's headings are within (-2π, 2π]; anything else (an
    // infinite or huge angle made MotionGraph::FromParts wrap it forever)
    // is corruption.
    if (!std::isfinite(e.end_root_xz.x) || !std::isfinite(e.end_root_xz.y) ||
        !(std::fabs(e.end_yaw_rad) <= kMaxStoredAngleRad)) {
      return r.Corrupt(absl::StrCat("edge ", &e - p.edges.data(),
                                    ": end pose (", e.end_root_xz.x, ", ",
                                    e.end_root_xz.y, ", ", e.end_yaw_rad,
                                    " rad) is not a finite floor pose"));
    }
  }
  MG_RETURN_IF_ERROR(ReadFootContacts(r, &p.foot_contacts));
  if (version >= 3) MG_RETURN_IF_ERROR(ReadBridges(r, p.transitions));
  if (!r.done()) return r.Corrupt("unexpected bytes after the last section");
  absl::StatusOr<MotionGraph> g = MotionGraph::FromParts(std::move(p));
  if (!g.ok()) return r.Corrupt(g.status().message());
  return g;
}

absl::Status WriteGraphFile(const std::string& path, const MotionGraph& graph) {
  return WriteFileAtomically(path, SerializeGraph(graph));
}

absl::StatusOr<MotionGraph> ReadGraphFile(const std::string& path) {
  MG_ASSIGN_OR_RETURN(std::string bytes, ReadFile(path, kMaxPayload + 64));
  return ParseGraph(bytes, path);
}

bool IsValidGraphName(absl::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
           (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
  });
}

}  // namespace motiongraph
