"""Byte-level helpers for the tests that craft library and engine files (docs/file-formats.md).

``with_crc`` recomputes the CRC-32 trailer after an edit, so a crafted file reaches the field
checks instead of being refused for its checksum. ``Layout`` finds the offsets of the fields
of a file written by this library (library part, history, expectation, recording section).
"""

import struct
import zlib

HEADER = 20           # magic, version, width, n_bits
PARAMS = 4 + 4 * 8 + 8  # max_length, four weights, capacity
NEXT_ID = HEADER + PARAMS
COUNT = NEXT_ID + 8
FIRST_RECORD = COUNT + 8


def with_crc(body: bytes) -> bytes:
    """``body`` (a file without its last 4 bytes) followed by its CRC-32."""
    return bytes(body) + struct.pack("<I", zlib.crc32(bytes(body)))


def recrc(data: bytes) -> bytes:
    """``data`` with its CRC-32 trailer recomputed."""
    return with_crc(bytes(data)[:-4])


def u64(data: bytes, offset: int) -> int:
    return struct.unpack_from("<Q", data, offset)[0]


def put_u64(data: bytearray, offset: int, value: int) -> None:
    struct.pack_into("<Q", data, offset, value)


def width(data: bytes) -> int:
    return struct.unpack_from("<I", data, 12)[0]


class Layout:
    """Offsets of the fields of a valid library or engine file."""

    def __init__(self, data: bytes):
        self.words = width(data) // 64
        state = 8 * self.words
        count = u64(data, COUNT)
        self.records = []  # (offset of the id, length)
        offset = FIRST_RECORD
        for _ in range(count):
            length = struct.unpack_from("<I", data, offset + 8)[0]
            self.records.append((offset, length))
            offset += 8 + 4 + 8 + 24 + length * state
        self.library_end = offset
        if data[:8] != b"BECCAENG":
            return
        history = struct.unpack_from("<I", data, offset)[0]
        offset += 4 + history * state
        has_expectation = data[offset]
        offset += 1
        if has_expectation:
            plan = struct.unpack_from("<I", data, offset + 12)[0]
            offset += 16 + plan * state
            observed = struct.unpack_from("<I", data, offset)[0]
            offset += 4 + observed * state
        self.recording = offset  # enabled flag; then threshold, capacity, forget_after, step, recorded
        self.recording_step = offset + 1 + 3 * 8

    def uses(self, record: int) -> int:
        """Offset of the ``uses`` counter of record ``record``."""
        return self.records[record][0] + 8 + 4 + 8


def widen(data: bytes, new_width: int) -> bytes:
    """A library file rewritten at ``new_width`` bits per state (each state padded with zero
    words), as a C++ program using SequenceLibrary<new_width> would write it."""
    layout = Layout(data)
    old_state = 8 * layout.words
    pad = b"\0" * (new_width // 8 - old_state)
    out = bytearray(data[:12]) + struct.pack("<I", new_width) + data[16:FIRST_RECORD]
    for offset, length in layout.records:
        out += data[offset:offset + 44]
        for i in range(length):
            start = offset + 44 + i * old_state
            out += data[start:start + old_state] + pad
    return with_crc(out)
