// SHA-256 (FIPS 180-4), a small implementation of our own: the checksum of a checkpoint's payload
// (src/io/checkpoint.hpp), so that a damaged or edited checkpoint is refused before any of it is
// read. Not used for security: it detects damage, anyone can recompute it.
#pragma once
#include <array>
#include <cstdint>
#include <string>

namespace micarl {

std::array<std::uint8_t, 32> sha256(const void* data, std::size_t size);
inline std::array<std::uint8_t, 32> sha256(const std::string& bytes) { return sha256(bytes.data(), bytes.size()); }
// The digest as 64 lowercase hex digits.
std::string sha256_hex(const std::string& bytes);

}  // namespace micarl
