#pragma once
// Base64 (RFC 4648, section 4: the standard alphabet, padded): how a `bytes` field of a
// message in MCAP's JSON encoding is written (an image, a point cloud's data).

#include <optional>
#include <string>
#include <string_view>

namespace parallax::recording {

std::string base64Encode(std::string_view bytes);
/// nullopt for text that is not padded base64 of the standard alphabet.
std::optional<std::string> base64Decode(std::string_view text);

}  // namespace parallax::recording
