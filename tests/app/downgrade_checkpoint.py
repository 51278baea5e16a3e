#!/usr/bin/python3
"""Rewrite a format-3 spsarl checkpoint as the format-2 file an spsarl before θ_best tracking
wrote for the same state: the θ_best record dropped from the end of the archive, θ_best's values
from the end of the payload, the format number 2 in the archive and the header, the header's
lengths and FNV-1a recomputed (include/spsarl/checkpoint/checkpoint.hpp). For the tests of a resume from
an old checkpoint.

usage: downgrade_checkpoint.py IN.ckpt OUT.ckpt"""
import re
import sys


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def main(src, dst):
    raw = open(src, "rb").read()
    head, payload = raw.split(b"\n\n", 1)
    fields = dict(line.split(b" ", 1) for line in head.split(b"\n")[1:])
    if fields[b"format_version"] != b"3":
        sys.exit(f"{src}: format {fields[b'format_version'].decode()}, expected 3")
    n_archive = int(fields[b"archive_bytes"])
    archive, values = payload[:n_archive], payload[n_archive:]
    # The archive's tail: ... saved_unix_time FLAG [first next iteration bits n], then Boost's
    # newline. A record's n (θ's size, as `spsarl train` writes it) is never 0: a last 0 is FLAG.
    body = archive.rstrip(b"\n")
    tail = body.rsplit(b" ", 6)
    if tail[-1] != b"0":
        if tail[1] != b"1":
            sys.exit(f"{src}: no θ_best record at the end of the archive")
        body = tail[0]
        values = values[: len(values) - 8 * int(tail[6])]
    else:
        body = body.rsplit(b" ", 1)[0]
    body, n = re.subn(rb"^(22 serialization::archive \d+ )3 ", rb"\g<1>2 ", body)
    if n != 1:
        sys.exit(f"{src}: archive does not start with format 3")
    archive = body + b"\n"
    payload = archive + values
    header = (b"spsarl-checkpoint\nformat_version 2\npayload_bytes %020d\npayload_fnv1a64 %016x\n"
              b"archive_bytes %020d\n\n" % (len(payload), fnv1a64(payload), len(archive)))
    open(dst, "wb").write(header + payload)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
