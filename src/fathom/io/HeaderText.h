#pragma once
// Small, strict parsers for the text headers (NRRD, MetaImage, VTK): numbers must parse whole,
// so a garbled header is reported instead of silently read as zero.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fathom {

std::string_view trim(std::string_view text);
std::string toLower(std::string_view text);
// A value from a file as a message may show it: printable ASCII kept, other bytes as \xNN, at
// most 24 characters (a binary file's "token" must not put raw bytes on the terminal).
std::string printableExcerpt(std::string_view text);
// Splits on runs of white space.
std::vector<std::string> splitWords(std::string_view text);

// Throw InputError "<context>: <what> '<text>' is not a number" and the like.
double parseDouble(std::string_view text, const std::string& context);
int64_t parseInteger(std::string_view text, const std::string& context);
std::vector<double> parseDoubles(std::string_view text, const std::string& context);
std::vector<int64_t> parseIntegers(std::string_view text, const std::string& context);

// Next line of `text` from `position` (which it advances past the newline); strips '\r'.
bool nextLine(std::string_view text, size_t& position, std::string_view& line);

// Natural ("human") order: "slice2" < "slice10".
bool naturalLess(const std::string& a, const std::string& b);

// Expands a printf-style pattern with one integer conversion ("quarter.%d", "img%03d.raw").
// Throws InputError when the pattern has no or several conversions.
std::string formatSliceName(const std::string& pattern, int64_t number, const std::string& context);

// The names "pattern" yields for first, first+step, ... through last (NRRD and MetaImage slice
// lists). Throws InputError for a zero step, a range that runs the wrong way, or more than
// `maxFiles` names.
std::vector<std::string> expandFilePattern(const std::string& pattern, int64_t first, int64_t last, int64_t step,
                                           const std::string& context, int64_t maxFiles = 1 << 20);

// Normalizes unit spellings ("micron", "um", "\u00B5m") to "µm"; other units pass through.
std::string normalizeUnit(std::string_view unit);

}  // namespace fathom
