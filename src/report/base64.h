#pragma once
// Base64 (RFC 4648, with padding) for the typed arrays of a replay document (replay_document.h):
// little-endian float32 / int16 / uint32 arrays travel as base64 strings inside its JSON.

#include <cstdint>
#include <string>
#include <vector>

namespace hoverguard {

std::string Base64Encode(const void* data, std::size_t bytes);
// Throws std::invalid_argument naming `what` for a character outside the alphabet or a length
// that is not a multiple of 4.
std::vector<std::uint8_t> Base64Decode(const std::string& text, const std::string& what);

template <typename T>
std::string Base64Array(const std::vector<T>& values) {
  return Base64Encode(values.data(), values.size() * sizeof(T));
}

}  // namespace hoverguard
