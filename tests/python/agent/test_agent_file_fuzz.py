"""A bounded fuzz run of the agent file's parser (the atheris target, tests/fuzz/
fuzz_agent_file.py, runs longer campaigns): mutated descriptions and engines, repacked with
correct lengths and checksums, must load or raise ValueError, and what loads must round-trip.
"""

import pathlib
import struct
import zlib

import numpy as np
import pytest

import becca_cpp as bc

CORPUS = pathlib.Path(__file__).resolve().parents[2] / "fuzz" / "corpus_agent"
HEADER = struct.Struct("<8sIQQ")


def parts(data):
    _, _, json_length, engine_length = HEADER.unpack_from(data)
    start = HEADER.size
    return bytearray(data[start:start + json_length]), bytearray(data[start + json_length:-4])


def pack(text, engine):
    body = HEADER.pack(b"BECCAAGT", 1, len(text), len(engine)) + bytes(text) + bytes(engine)
    return body + struct.pack("<I", zlib.crc32(body))


def mutate(part, rng):
    for _ in range(int(rng.integers(1, 4))):
        kind = rng.integers(4)
        at = int(rng.integers(len(part)))
        if kind == 0:
            part[at] ^= 1 << int(rng.integers(8))
        elif kind == 1:
            part[at] = int(rng.choice(list(b'{}[]",:0123456789-eE.tfn')))
        elif kind == 2:
            del part[at:at + int(rng.integers(1, 8))]
        else:
            part[at:at] = bytes(rng.integers(32, 127, int(rng.integers(1, 8))).astype(np.uint8))
    return part


@pytest.mark.parametrize("name", ["agent_paper.becca", "agent_chains.becca"])
def test_mutated_agent_files_load_or_raise_value_error(name):
    data = (CORPUS / name).read_bytes()
    rng = np.random.default_rng(0)
    loaded = 0
    for case in range(150):
        text, engine = parts(data)
        if case % 2:
            text = mutate(text, rng)
        else:
            engine = mutate(engine, rng)
            if case % 4:
                engine[-4:] = struct.pack("<I", zlib.crc32(bytes(engine[:-4])))
        try:
            agent = bc.Agent.from_bytes(pack(text, engine))
        except ValueError:
            continue
        loaded += 1
        again = agent.to_bytes()
        assert bc.Agent.from_bytes(again).to_bytes() == again
    assert loaded < 150  # the mutations do reach the checks
