#!/usr/bin/env python3
"""Writes the NatNet corpus of malformed packets (components/common/natnet/test/corpus).

Each file is named <message>_<version>__<expected error>__<what>.bin and must be rejected
by the decoder with that error (natnet_corpus_test); the fuzz target starts from them too.
Packets are built here from the documented layout (docs/natnet.md), independently of the
C++ encoder. Run from anywhere: python3 make_corpus.py
"""
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def msg(mid, payload, length=None):
    return struct.pack("<HH", mid, len(payload) if length is None else length) + payload


def rigid_body(rid=1):
    return struct.pack("<i3f4ffh", rid, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 0.001, 1)


def frame_payload(v41=False, rb_section=None, eod=0, count_override=None):
    def section(count, body):
        return struct.pack("<i", count) + (struct.pack("<i", len(body)) if v41 else b"") + body
    p = struct.pack("<i", 77)
    p += section(0, b"")                  # marker sets
    p += section(0, b"")                  # other markers
    p += rb_section if rb_section is not None else section(
        1 if count_override is None else count_override, rigid_body())
    p += section(0, b"")                  # skeletons
    if v41:
        p += section(0, b"")              # assets
    p += section(0, b"")                  # labeled markers
    p += section(0, b"")                  # force plates
    p += section(0, b"")                  # devices
    p += struct.pack("<IId3Q", 0, 0, 1.5, 10, 20, 30)
    if v41:
        p += struct.pack("<II", 0, 0)
    p += struct.pack("<hi", 0, eod)
    return p


def server_info(payload_len=279):
    p = b"Motive".ljust(256, b"\0") + bytes([3, 1, 0, 0, 4, 1, 0, 0])
    p += struct.pack("<QHB4B", 10_000_000, 1511, 1, 239, 255, 42, 99)
    return p[:payload_len]


def write(name, data):
    with open(os.path.join(OUT, name + ".bin"), "wb") as f:
        f.write(data)


def main():
    os.makedirs(OUT, exist_ok=True)
    for old in os.listdir(OUT):
        os.remove(os.path.join(OUT, old))
    good31 = frame_payload()
    good41 = frame_payload(v41=True)
    write("frame_3.1__truncated_header__two_bytes", b"\x07\x00")
    write("frame_3.1__wrong_message__id_99", msg(99, good31))
    write("frame_3.1__length_mismatch__cut_in_suffix", msg(7, good31, len(good31))[:-10])
    write("frame_3.1__trailing_bytes__one_extra", msg(7, good31) + b"\0")
    write("frame_3.1__count_too_large__length_patched_cut_in_rigid_body", msg(7, good31[:40]))
    write("frame_3.1__truncated__length_patched_cut_in_end_tag", msg(7, good31[:-3]))
    write("frame_3.1__negative_count__rigid_bodies_minus_1", msg(7, frame_payload(count_override=-1)))
    write("frame_3.1__count_too_large__rigid_bodies_1e6", msg(7, frame_payload(count_override=1_000_000)))
    ms = struct.pack("<i", 1) + b"quadquad"  # marker set name without NUL up to the end
    write("frame_3.1__unterminated_string__marker_set_name", msg(7, struct.pack("<i", 1) + ms))
    write("frame_3.1__bad_end_tag__tag_7", msg(7, frame_payload(eod=7)))
    write("frame_3.0__unparsed_bytes__4.1_packet_read_as_3.0", msg(7, good41))
    write("frame_4.1__section_size__3.1_packet_read_as_4.1", msg(7, good31))
    bad_size = struct.pack("<ii", 1, 30) + rigid_body()  # byte count 30, content 38
    write("frame_4.1__section_size__rigid_body_count_30", msg(7, frame_payload(v41=True, rb_section=bad_size)))
    huge = struct.pack("<ii", 1, 60000) + rigid_body()
    write("frame_4.1__section_size__byte_count_beyond_packet", msg(7, frame_payload(v41=True, rb_section=huge)))
    write("frame_2.9__unsupported_version__old_bitstream", msg(7, good31))
    write("frame_3.1__oversized__70000_bytes", msg(7, b"", 0) + bytes(70000))
    write("serverinfo_4.1__truncated__cut_in_connection_info", msg(1, server_info(270)))
    write("serverinfo_4.1__truncated__cut_in_name", msg(1, server_info(100)))
    write("serverinfo_4.1__wrong_message__frame_id", msg(7, server_info()))
    rb_desc31 = b"quad\0" + struct.pack("<ii3fi", 1, -1, 0, 0, 0, 2) + struct.pack("<6f2i", *([0.0] * 6), 1, 2)
    write("modeldef_3.1__unknown_dataset__asset_before_4.1",
          msg(5, struct.pack("<ii", 2, 1) + rb_desc31 + struct.pack("<i", 6) + b"x\0"))
    write("modeldef_4.0__count_too_large__marker_names_missing",
          msg(5, struct.pack("<ii", 1, 1) + rb_desc31))
    write("modeldef_4.1__section_size__dataset_count_too_small",
          msg(5, struct.pack("<iii", 1, 1, 10) + rb_desc31))
    write("modeldef_3.1__count_too_large__datasets_1e6", msg(5, struct.pack("<i", 1_000_000)))
    write("modeldef_3.1__truncated__rigid_body_cut", msg(5, struct.pack("<ii", 1, 1) + rb_desc31[:20]))
    write("modeldef_3.1__unparsed_bytes__extra_after_last", msg(5, struct.pack("<ii", 1, 1) + rb_desc31 + b"\1\2"))


if __name__ == "__main__":
    main()
