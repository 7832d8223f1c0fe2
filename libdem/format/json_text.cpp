#include "libdem/format/json_text.hpp"

#include <stdexcept>

namespace dem {

std::string jsonText(const Json& value) {
    return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void fitStringWithin(Json& value, const std::string& key, std::size_t bytes) {
    std::string text = jsonText(value);
    if (text.size() <= bytes) return;
    const std::string original = value.at(key).get<std::string>();
    std::size_t keep = original.size();
    while (text.size() > bytes) {
        const std::size_t excess = text.size() - bytes;
        if (keep == 0)
            throw std::length_error("a JSON text of " + std::to_string(text.size()) +
                                    " bytes cannot be made to fit " + std::to_string(bytes) +
                                    " by shortening '" + key + "'");
        // Escaping can make a cut byte cost up to six in the text: cut at least the excess.
        keep = excess >= keep ? 0 : keep - excess;
        while (keep > 0 && (static_cast<unsigned char>(original[keep]) & 0xC0) == 0x80)
            --keep; // not inside a UTF-8 sequence
        value[key] = original.substr(0, keep) + " [... " + std::to_string(original.size() - keep) +
                     " bytes cut]";
        text = jsonText(value);
    }
}

} // namespace dem
