#!/usr/bin/python3
"""Rewrite a format-4 (or format-3) spsarl checkpoint as the older file an earlier spsarl wrote
for the same state (include/spsarl/checkpoint/checkpoint.hpp), for the tests of a resume from an
old checkpoint:
  --to 3: without θ_best's observation statistics (their length dropped from the archive's θ_best
          record, their values from the end of the payload);
  --to 2 (the default): from before θ_best tracking (the whole θ_best record and its values).
The format number is changed in the archive and the header, and the header's lengths and FNV-1a
recomputed.

usage: downgrade_checkpoint.py [--to 2|3] IN.ckpt OUT.ckpt"""
import re
import sys


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def main(src, dst, to):
    raw = open(src, "rb").read()
    head, payload = raw.split(b"\n\n", 1)
    fields = dict(line.split(b" ", 1) for line in head.split(b"\n")[1:])
    fmt = int(fields[b"format_version"])
    if fmt not in (3, 4) or to >= fmt:
        sys.exit(f"{src}: format {fmt}, cannot be rewritten as format {to}")
    n_archive = int(fields[b"archive_bytes"])
    archive, values = payload[:n_archive], payload[n_archive:]
    # The archive's tail: ... saved_unix_time FLAG [first next iteration bits n (n_stats)], then
    # Boost's newline. A record's n (θ's size, as `spsarl train` writes it) is never 0, and train
    # always writes the record (FLAG 1).
    body = archive.rstrip(b"\n")
    k = 6 if fmt == 3 else 7
    tail = body.rsplit(b" ", k)
    if len(tail) == k + 1 and tail[1] == b"1" and tail[6] != b"0":
        n_theta, n_stats = int(tail[6]), int(tail[7]) if fmt == 4 else 0
        values = values[: len(values) - 8 * n_stats]  # the statistics' values come last
        if to == 3:
            body = b" ".join(tail[:7])
        else:
            body = tail[0]
            values = values[: len(values) - 8 * n_theta]
    elif body.endswith(b" 0"):
        if to == 2:
            body = body[:-2]
    else:
        sys.exit(f"{src}: no θ_best record at the end of the archive")
    body, n = re.subn(rb"^(22 serialization::archive \d+ )%d " % fmt, rb"\g<1>%d " % to, body)
    if n != 1:
        sys.exit(f"{src}: archive does not start with format {fmt}")
    archive = body + b"\n"
    payload = archive + values
    header = (b"spsarl-checkpoint\nformat_version %d\npayload_bytes %020d\npayload_fnv1a64 %016x\n"
              b"archive_bytes %020d\n\n" % (to, len(payload), fnv1a64(payload), len(archive)))
    open(dst, "wb").write(header + payload)


if __name__ == "__main__":
    args = sys.argv[1:]
    to = 2
    if len(args) == 4 and args[0] == "--to" and args[1] in ("2", "3"):
        to, args = int(args[1]), args[2:]
    if len(args) != 2:
        sys.exit(__doc__)
    main(args[0], args[1], to)
