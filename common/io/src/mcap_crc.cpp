// CRC-32 (reflected 0xEDB88320, init and final xor 0xFFFFFFFF), sliced by 8: a run writes tens of megabytes of
// MCAP and every byte goes through it twice (its chunk's CRC and the data section's).
#include <array>

#include "tandem/io/mcap_writer.hpp"

namespace tandem::io::mcap {

namespace {

using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

constexpr Tables make_tables() {
  Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t s = 1; s < 8; ++s)
    for (std::size_t i = 0; i < 256; ++i) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
  return t;
}

constexpr Tables kTables = make_tables();

constexpr std::uint32_t kPoly = 0xEDB88320u;

/// a * b modulo the CRC polynomial, in the reflected bit order of the CRC (bit 31 is x^0).
constexpr std::uint32_t multiply_mod_p(std::uint32_t a, std::uint32_t b) {
  std::uint32_t product = 0;
  for (std::uint32_t m = 1u << 31; m != 0 && a != 0; m >>= 1) {
    if (a & m) {
      product ^= b;
      a ^= m;
    }
    b = (b & 1u) ? (b >> 1) ^ kPoly : b >> 1;
  }
  return product;
}

/// x^(2^k) modulo the polynomial for k = 0..63.
constexpr std::array<std::uint32_t, 64> make_powers() {
  std::array<std::uint32_t, 64> t{};
  std::uint32_t p = 1u << 30;  // x^1
  for (auto& e : t) {
    e = p;
    p = multiply_mod_p(p, p);
  }
  return t;
}
constexpr std::array<std::uint32_t, 64> kPowers = make_powers();

}  // namespace

std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t length_b) {
  // CRC(a b) = CRC(a) * x^(8 length_b) + CRC(b) modulo the polynomial (the pre- and post-inversions cancel out).
  std::uint32_t x = 1u << 31;  // x^0
  for (std::size_t k = 3; length_b != 0; length_b >>= 1, ++k)
    if (length_b & 1u) x = multiply_mod_p(kPowers[k & 63], x);
  return multiply_mod_p(x, crc_a) ^ crc_b;
}

std::uint32_t crc32(std::string_view data, std::uint32_t crc) {
  std::uint32_t c = ~crc;
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  std::size_t n = data.size();
  while (n >= 8) {
    // Little-endian words, assembled bytewise: no alignment or host byte order assumed.
    const std::uint32_t lo = c ^ (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
                                  std::uint32_t{p[3]} << 24);
    c = kTables[7][lo & 0xFFu] ^ kTables[6][(lo >> 8) & 0xFFu] ^ kTables[5][(lo >> 16) & 0xFFu] ^
        kTables[4][lo >> 24] ^ kTables[3][p[4]] ^ kTables[2][p[5]] ^ kTables[1][p[6]] ^ kTables[0][p[7]];
    p += 8;
    n -= 8;
  }
  while (n-- > 0) c = (c >> 8) ^ kTables[0][(c ^ *p++) & 0xFFu];
  return ~c;
}

}  // namespace tandem::io::mcap
