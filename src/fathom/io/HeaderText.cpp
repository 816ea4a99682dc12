#include "fathom/io/HeaderText.h"

#include <cctype>
#include <charconv>
#include <cstdio>

#include "fathom/core/Error.h"

namespace fathom {

std::string_view trim(std::string_view text) {
  size_t begin = 0, end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  return text.substr(begin, end - begin);
}

std::string printableExcerpt(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 24)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    }
  }
  return text.size() > 24 ? out + "..." : out;
}

std::string toLower(std::string_view text) {
  std::string result(text);
  for (char& c : result) c = char(std::tolower(static_cast<unsigned char>(c)));
  return result;
}

std::vector<std::string> splitWords(std::string_view text) {
  std::vector<std::string> words;
  size_t position = 0;
  while (position < text.size()) {
    while (position < text.size() && std::isspace(static_cast<unsigned char>(text[position]))) ++position;
    size_t start = position;
    while (position < text.size() && !std::isspace(static_cast<unsigned char>(text[position]))) ++position;
    if (position > start) words.emplace_back(text.substr(start, position - start));
  }
  return words;
}

double parseDouble(std::string_view text, const std::string& context) {
  text = trim(text);
  double value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    // from_chars rejects "+1" and "nan"/"inf" spellings some writers use.
    std::string copy(text);
    char* stop = nullptr;
    value = std::strtod(copy.c_str(), &stop);
    if (copy.empty() || stop != copy.c_str() + copy.size())
      throw InputError(context + ": '" + std::string(text) + "' is not a number");
  }
  return value;
}

int64_t parseInteger(std::string_view text, const std::string& context) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  int64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty())
    throw InputError(context + ": '" + std::string(text) + "' is not an integer");
  return value;
}

std::vector<double> parseDoubles(std::string_view text, const std::string& context) {
  std::vector<double> values;
  for (const auto& word : splitWords(text)) values.push_back(parseDouble(word, context));
  return values;
}

std::vector<int64_t> parseIntegers(std::string_view text, const std::string& context) {
  std::vector<int64_t> values;
  for (const auto& word : splitWords(text)) values.push_back(parseInteger(word, context));
  return values;
}

bool nextLine(std::string_view text, size_t& position, std::string_view& line) {
  if (position >= text.size()) return false;
  size_t end = text.find('\n', position);
  if (end == std::string_view::npos) end = text.size();
  line = text.substr(position, end - position);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  // Never past the end: callers use `position` as the offset of what follows the header.
  position = end < text.size() ? end + 1 : text.size();
  return true;
}

bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    bool digitA = std::isdigit(static_cast<unsigned char>(a[i])), digitB = std::isdigit(static_cast<unsigned char>(b[j]));
    if (digitA && digitB) {
      size_t startA = i, startB = j;
      while (startA < a.size() && a[startA] == '0') ++startA;
      while (startB < b.size() && b[startB] == '0') ++startB;
      size_t endA = startA, endB = startB;
      while (endA < a.size() && std::isdigit(static_cast<unsigned char>(a[endA]))) ++endA;
      while (endB < b.size() && std::isdigit(static_cast<unsigned char>(b[endB]))) ++endB;
      if (endA - startA != endB - startB) return endA - startA < endB - startB;
      int order = a.compare(startA, endA - startA, b, startB, endB - startB);
      if (order != 0) return order < 0;
      i = endA;
      j = endB;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;
}

std::string formatSliceName(const std::string& pattern, int64_t number, const std::string& context) {
  // Accept exactly one %[0][width]d/i/u conversion (and %% escapes); anything else could make
  // snprintf read arguments that are not there.
  int conversions = 0;
  std::string result;
  for (size_t index = 0; index < pattern.size(); ++index) {
    if (pattern[index] != '%') {
      result += pattern[index];
      continue;
    }
    if (index + 1 < pattern.size() && pattern[index + 1] == '%') {
      result += '%';
      ++index;
      continue;
    }
    size_t cursor = index + 1;
    bool zeroPad = cursor < pattern.size() && pattern[cursor] == '0';
    if (zeroPad) ++cursor;
    int width = 0;
    while (cursor < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[cursor])) && width < 100)
      width = width * 10 + (pattern[cursor++] - '0');
    if (cursor >= pattern.size() || (pattern[cursor] != 'd' && pattern[cursor] != 'i' && pattern[cursor] != 'u'))
      throw InputError(context + ": file name pattern '" + pattern + "' must hold one %d conversion");
    if (width > 32) throw InputError(context + ": file name pattern '" + pattern + "' has an absurd field width");
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, zeroPad ? "%0*lld" : "%*lld", width, static_cast<long long>(number));
    result += buffer;
    ++conversions;
    index = cursor;
  }
  if (conversions != 1)
    throw InputError(context + ": file name pattern '" + pattern + "' must hold exactly one %d conversion");
  return result;
}

std::vector<std::string> expandFilePattern(const std::string& pattern, int64_t first, int64_t last, int64_t step,
                                           const std::string& context, int64_t maxFiles) {
  if (step == 0) throw InputError(context + ": file name pattern step is 0");
  if ((last - first) / step < 0 || (last != first && (last - first > 0) != (step > 0)))
    throw InputError(context + ": file name range " + std::to_string(first) + ".." + std::to_string(last) +
                     " does not run in the direction of step " + std::to_string(step));
  int64_t count = (last - first) / step + 1;
  if (count > maxFiles) throw InputError(context + ": file name pattern names too many files (" + std::to_string(count) + ")");
  std::vector<std::string> names;
  names.reserve(size_t(count));
  for (int64_t index = 0; index < count; ++index) names.push_back(formatSliceName(pattern, first + index * step, context));
  return names;
}

std::string normalizeUnit(std::string_view unit) {
  std::string text(trim(unit));
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') text = text.substr(1, text.size() - 2);
  std::string lower = toLower(text);
  if (lower == "micron" || lower == "microns" || lower == "um" || lower == "\\u00b5m" || lower == "micrometer" ||
      lower == "micrometre" || lower == "\xb5m" || text == "\xc2\xb5m" || text == "\xce\xbcm" || text == "µm")
    return "µm";
  if (lower == "millimeter" || lower == "millimetre") return "mm";
  if (lower == "nanometer" || lower == "nanometre") return "nm";
  if (lower == "pixel" || lower == "pixels") return "";
  return text;
}

}  // namespace fathom
