#include "libdem/format/json_text.hpp"

#include <stdexcept>

namespace dem {

std::string jsonText(const Json& value) {
    return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void fitStringWithin(Json& value, const std::string& key, std::size_t bytes) {
    if (jsonText(value).size() <= bytes) return;
    const std::string original = value.at(key).get<std::string>();
    // The longest prefix (at a character boundary) that fits with its mark: escaping makes a
    // byte's cost in the text anything from one to six bytes, so search rather than subtract.
    auto boundary = [&](std::size_t keep) {
        while (keep > 0 && keep < original.size() &&
               (static_cast<unsigned char>(original[keep]) & 0xC0) == 0x80)
            --keep; // not inside a UTF-8 sequence
        return keep;
    };
    auto cut = [&](std::size_t keep) {
        return original.substr(0, keep) + " [... " + std::to_string(original.size() - keep) +
               " bytes cut]";
    };
    auto fits = [&](std::size_t keep) {
        value[key] = cut(keep);
        return jsonText(value).size() <= bytes;
    };
    if (!fits(0))
        throw std::length_error("a JSON text cannot be made to fit " + std::to_string(bytes) +
                                " bytes by shortening '" + key + "'");
    std::size_t lo = 0, hi = original.size(); // fits(lo); the whole does not fit
    while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        (fits(boundary(mid)) ? lo : hi) = mid;
    }
    value[key] = cut(boundary(lo));
}

} // namespace dem
