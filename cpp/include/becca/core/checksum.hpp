// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF),
// the trailer of the library and engine files (docs/file-formats.md). The same CRC as zlib's
// crc32(), so a saved file can be checked with any standard tool.
#pragma once

#include <cstddef>
#include <cstdint>

namespace becca {

// CRC-32 of `size` bytes at `data`. To checksum data in pieces, pass the previous result as
// `crc`: crc32(b, nb, crc32(a, na)) == crc32(a followed by b).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace becca
