#!/usr/bin/env python3
"""The fuzz corpora of the import readers, cut from the recordings of
`scripts/make_import_fixtures.py` (run that first; needs `pip install mcap
mcap-ros2-support`). Run from the repository root:

    python3 scripts/make_import_fuzz_corpus.py

Writes `crates/urdfcal/tests/fuzz_corpus/cdr/`: the CDR payloads of two messages of the
bag (an arm message and a gripper-only one) and a big-endian message made by hand; and
`crates/urdfcal/tests/fuzz_corpus/import/`: a small MCAP file (the bag's first 25
joint-state messages, no compression and no CRCs, so that mutations reach the CDR), the
first 25 rows of the rostopic CSV and the first 40 rows of each tracker file.
"""

import struct

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

SRC = "crates/urdfcal/tests/data/import"
DST = "crates/urdfcal/tests/fuzz_corpus"


def main():
    with open(f"{SRC}/bag/bag_0.mcap", "rb") as f:
        msgs = [(s, c, m) for s, c, m in make_reader(f).iter_messages(topics=["/robot/joint_states"])]
    arm = next(m for _, _, m in msgs if len(m.data) > 200)
    grip = next(m for _, _, m in msgs if len(m.data) < 200)
    open(f"{DST}/cdr/arm.bin", "wb").write(arm.data)
    open(f"{DST}/cdr/gripper.bin", "wb").write(grip.data)
    # Big-endian: stamp 7 s, frame_id "", one name "a", position [0.25], no velocity/effort.
    be = bytes([0, 0, 0, 0]) + struct.pack(">iIIxxxx", 7, 0, 1)
    be += struct.pack(">I", 1) + struct.pack(">I", 2) + b"a\0" + b"\0\0"
    be += struct.pack(">I", 1) + struct.pack(">d", 0.25) + struct.pack(">II", 0, 0)
    open(f"{DST}/cdr/big_endian.bin", "wb").write(be)

    schema, channel = msgs[0][0], msgs[0][1]
    with open(f"{DST}/import/small.mcap", "wb") as f:
        w = Writer(f, compression=CompressionType.NONE, enable_crcs=False)
        w.start(profile="ros2")
        sid = w.register_schema(schema.name, schema.encoding, schema.data)
        cid = w.register_channel(channel.topic, channel.message_encoding, sid)
        for _, _, m in msgs[:25]:
            w.add_message(cid, m.log_time, m.data, m.publish_time, m.sequence)
        w.finish()
    for name, rows in (("joint_states.csv", 25), ("tracker.csv", 40), ("tracker_mm.csv", 40)):
        lines = open(f"{SRC}/{name}").read().splitlines(True)
        open(f"{DST}/import/{name}", "w").writelines(lines[: rows + 1])


if __name__ == "__main__":
    main()
