#!/usr/bin/env python3
"""Reads a recording's trajectory_samples (and servo_state) with the pure-Python `rosbags`
package, for comparison with bench_retrain's C++ reader (bag_io, on rosbag) on the same bag.

Not a ROS script: it runs in a virtual environment holding `rosbags` (make bench-rosbags makes
one in .ws/venv-rosbags), and needs none of this package's Python modules. The message types
are registered from the definitions the bag's connections carry.

Prints, per pass (best of --repetitions): samples per second for
  - iterating the raw messages of both topics (no decoding), and
  - decoding both topics into message objects, as a reader for retraining must.
"""
import argparse
import sys
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', help='a bag written by bench_retrain --write_bag')
    parser.add_argument('--repetitions', type=int, default=3)
    args = parser.parse_args()
    try:
        from rosbags.rosbag1 import Reader
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    except ImportError:
        sys.exit('bench_rosbags_read.py: the rosbags package is missing; run it in a venv with '
                 '`pip install rosbags` (make bench-rosbags does)')

    topics = ('/trajectory_samples', '/servo_state')

    def one_pass(decode):
        start = time.perf_counter()
        with Reader(args.bag) as reader:
            connections = [c for c in reader.connections if c.topic in topics]
            if not any(c.topic == topics[0] for c in connections):
                sys.exit(f'{args.bag}: no messages on topic {topics[0]}')
            typestore = get_typestore(Stores.ROS1_NOETIC)
            for c in connections:
                typestore.register(get_types_from_msg(c.msgdef.data, c.msgtype))
            samples = 0
            for connection, _, raw in reader.messages(connections=connections):
                if decode:
                    msg = typestore.deserialize_ros1(raw, connection.msgtype)
                    if connection.topic == topics[0]:
                        samples += 1
                        _ = (msg.trial, msg.t, msg.f3, msg.delta_f3)
                    else:
                        _ = (msg.phase, msg.trial)
                elif connection.topic == topics[0]:
                    samples += 1
        return samples, time.perf_counter() - start

    for name, decode in (('iterate raw, both topics', False), ('decode both topics', True)):
        runs = [one_pass(decode) for _ in range(args.repetitions)]
        samples, seconds = min(runs, key=lambda r: r[1])
        print(f'rosbags {name}: {samples} samples in {seconds:.3f} s = '
              f'{samples / seconds / 1e6:.3f} x 10^6 samples/s (best of {args.repetitions})')


if __name__ == '__main__':
    main()
