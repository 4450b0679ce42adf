#!/usr/bin/env python3
"""Print one sha256 per topic over a log's message payloads, in log order.

Two logs whose lines agree carry the same messages bit for bit on every
topic, whatever their chunking, compression or metadata (provenance, wall
times) say. Used to show that a change left a run's behaviour alone:

    python3 -m pip install mcap
    python3 scripts/log_digest.py before.mcap > before.txt
    python3 scripts/log_digest.py after.mcap > after.txt
    diff before.txt after.txt
"""

import hashlib
import sys

from mcap.reader import make_reader


def digests(path):
    per_topic = {}
    counts = {}
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        for _schema, channel, message in reader.iter_messages(log_time_order=True):
            digest = per_topic.setdefault(channel.topic, hashlib.sha256())
            digest.update(message.log_time.to_bytes(8, "little"))
            digest.update(len(message.data).to_bytes(8, "little"))
            digest.update(message.data)
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return {topic: (counts[topic], d.hexdigest()) for topic, d in per_topic.items()}


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: log_digest.py LOG.mcap")
    for topic, (count, digest) in sorted(digests(sys.argv[1]).items()):
        print(f"{topic} {count} {digest}")


if __name__ == "__main__":
    main()
