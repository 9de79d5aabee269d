"""atheris fuzz target for the agent file (python/becca_cpp/_agent_file.py, Agent.from_bytes).

    python3 tests/fuzz/fuzz_agent_file.py -runs=2000 -max_len=65536 tests/fuzz/corpus_agent

Any input must either load or raise ValueError (never another exception, never a crash), and
whatever loads must save bytes that load again to the same bytes. The custom mutator keeps
the container valid so the parsers behind it are reached: it splits a file into its JSON
description and its engine, lets atheris mutate one of them (fixing the engine's own CRC-32
3 times in 4), and repacks them with correct lengths and checksum; now and then it mutates
the raw bytes instead, to exercise the container's own checks.
"""

import struct
import sys
import zlib

import atheris

with atheris.instrument_imports():
    import becca_cpp as bc
    from becca_cpp import _agent_file

_HEADER = struct.Struct("<8sIQQ")


def split(data: bytes):
    """(description bytes, engine bytes) of a well-formed container, else None."""
    if len(data) < _HEADER.size + 4:
        return None
    magic, version, json_length, engine_length = _HEADER.unpack_from(data)
    if magic != _agent_file.AGENT_FILE_MAGIC or _HEADER.size + json_length + engine_length + 4 != len(data):
        return None
    start = _HEADER.size
    return data[start:start + json_length], data[start + json_length:start + json_length + engine_length]


def pack(text: bytes, engine: bytes) -> bytes:
    body = _HEADER.pack(_agent_file.AGENT_FILE_MAGIC, _agent_file.AGENT_FILE_VERSION, len(text), len(engine))
    body += text + engine
    return body + struct.pack("<I", zlib.crc32(body))


def custom_mutator(data: bytes, max_size: int, seed: int) -> bytes:
    parts = split(data)
    if parts is None or seed % 8 == 0:
        mutated = atheris.Mutate(data, max_size)
        return mutated[:-4] + struct.pack("<I", zlib.crc32(mutated[:-4])) if len(mutated) > 4 else mutated
    text, engine = parts
    room = max_size - _HEADER.size - 4  # bytes for the two parts together
    if seed % 2:
        if room - len(engine) < 1:
            return atheris.Mutate(data, max_size)
        text = atheris.Mutate(text, room - len(engine))
    else:
        if room - len(text) < 1:
            return atheris.Mutate(data, max_size)
        engine = atheris.Mutate(engine, room - len(text))
        if seed % 4 != 2 and len(engine) > 4:
            engine = engine[:-4] + struct.pack("<I", zlib.crc32(engine[:-4]))
    return pack(text, engine)


def test_one_input(data: bytes) -> None:
    try:
        agent = bc.Agent.from_bytes(data)
    except ValueError:
        return
    again = agent.to_bytes()
    if bc.Agent.from_bytes(again).to_bytes() != again:
        raise AssertionError("a loaded agent does not round-trip")


def main():
    atheris.Setup(sys.argv, test_one_input, custom_mutator=custom_mutator)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
