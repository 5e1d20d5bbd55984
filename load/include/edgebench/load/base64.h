// Base64 (RFC 4648, standard alphabet, '=' padding): binary data inside JSON text (glTF data:
// URIs, the dedupe geometry in prep's journal). Cost: one pass.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace edgebench {

std::string base64_encode(std::string_view bytes);
// The bytes, or nullopt when `text` holds a character outside the alphabet before its padding.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace edgebench
