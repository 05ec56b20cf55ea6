#!/usr/bin/python3
"""Counts which motiongraph-server replica answers each call made through one gRPC channel.

Through a load balancer, GetServerStats reports whichever replica answered it (its server_id
is hostname:pid), so N calls on one channel show how the calls were spread. The script also
runs random walks through the same channel and reads, per replica, how many RandomWalk calls
it served with OK (from the counters in GetServerStats), so "both replicas serve requests"
means real syntheses, not only stats calls (counted as the difference of the counters read
before and after the walks).

  replica_counts.py --target 127.0.0.1:50051 [--lb round_robin] [--calls 20] [--walks 6]
                    [--expect-replicas 2]

--target is any gRPC target: host:port (a proxy), or "ipv4:127.0.0.1:50061,127.0.0.1:50062"
with --lb round_robin for client-side balancing. Prints one line per replica and a JSON
summary line; exit 0 when at least --expect-replicas replicas answered stats calls and each
of those served at least one walk, else 1.

Uses the example client's module (client/python/motiongraph_client.py) for the generated
stubs: $MOTIONGRAPH_PYTHON_STUBS, the build tree, or protoc on the fly.
"""

import argparse
import collections
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "client", "python"))
import motiongraph_client as mc  # noqa: E402  (finds or generates the stubs)

grpc = mc.grpc
pb = mc.pb
pb_grpc = mc.pb_grpc


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", required=True)
    parser.add_argument("--lb", default="", help="load-balancing policy, e.g. round_robin")
    parser.add_argument("--calls", type=int, default=20, help="GetServerStats calls")
    parser.add_argument("--walks", type=int, default=6, help="RandomWalk calls")
    parser.add_argument("--graph", default="walk-run")
    parser.add_argument("--expect-replicas", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=30.0)
    args = parser.parse_args()

    options = [("grpc.max_receive_message_length", 64 << 20)]
    if args.lb:
        options.append(("grpc.lb_policy_name", args.lb))
    channel = grpc.insecure_channel(args.target, options=options)
    grpc.channel_ready_future(channel).result(timeout=args.timeout)
    stub = pb_grpc.MotionGraphServiceStub(channel)

    def sweep():
        """N stats calls: who answered how often, and each replica's RandomWalk OK count."""
        answered = collections.Counter()
        walks = {}
        for _ in range(args.calls):
            stats = stub.GetServerStats(pb.GetServerStatsRequest(), timeout=args.timeout)
            answered[stats.server_id] += 1
            walks[stats.server_id] = sum(
                c.count for c in stats.counts if c.method == "RandomWalk" and c.code == "OK")
        return answered, walks

    # Counters before and after the walks: the difference is what this run made each serve.
    _, walks_before = sweep()
    for i in range(args.walks):
        request = pb.RandomWalkRequest(graph=args.graph, seconds=2.0, seed=i + 1,
                                     client_tag="replica_counts")
        frames = 0
        for message in stub.RandomWalk(request, timeout=args.timeout):
            if message.HasField("chunk"):
                frames += len(message.chunk.frames)
        if frames == 0:
            print("replica_counts: walk %d returned no frames" % i, file=sys.stderr)
            return 1

    answered, walks_after = sweep()
    channel.close()
    walks_served = {s: n - walks_before.get(s, 0) for s, n in walks_after.items()}

    for server_id in sorted(answered):
        print("replica %-24s answered %3d of %d stats calls, served %d walk(s)"
              % (server_id, answered[server_id], args.calls, walks_served[server_id]))
    summary = {
        "target": args.target,
        "lb": args.lb or "default",
        "stats_calls": dict(answered),
        "walks_served": walks_served,
    }
    print(json.dumps(summary, sort_keys=True))
    serving = [s for s in answered if walks_served[s] > 0]
    if len(answered) < args.expect_replicas or len(serving) < args.expect_replicas:
        print("replica_counts: expected %d replicas answering and serving walks, got %d and %d"
              % (args.expect_replicas, len(answered), len(serving)), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
