#include "becca/core/checksum.hpp"

#include <array>

namespace becca {

namespace {

// One entry per byte value: the CRC register after shifting that byte through it.
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t byte = 0; byte < 256; ++byte) {
    std::uint32_t reg = byte;
    for (int bit = 0; bit < 8; ++bit) reg = (reg & 1u) ? (reg >> 1) ^ 0xEDB88320u : reg >> 1;
    table[byte] = reg;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint32_t reg = ~crc;  // undo the previous final xor to continue from its register
  for (std::size_t i = 0; i < size; ++i) reg = kCrcTable[(reg ^ bytes[i]) & 0xFFu] ^ (reg >> 8);
  return ~reg;
}

}  // namespace becca
