#pragma once
// Every JSON text dem2d writes or stores comes from nlohmann::json (keys kept in the order
// given). Text that is not valid UTF-8 is stored with U+FFFD in place of the bad bytes rather
// than refused: an error message must still reach the event log.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

namespace dem {

using Json = nlohmann::ordered_json;

/// Compact JSON text of `value`.
std::string jsonText(const Json& value);
/// Shortens the string at `value[key]` (cut at a character boundary, marked "[... N bytes cut]")
/// until jsonText(value) has at most `bytes` bytes; for a detail that must fit a stored cell, such
/// as an error message of any length. Throws std::length_error when cutting that string cannot
/// make it fit.
void fitStringWithin(Json& value, const std::string& key, std::size_t bytes);

} // namespace dem
