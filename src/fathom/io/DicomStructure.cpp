#include "fathom/io/DicomStructure.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <vector>
#include <string_view>

namespace fathom {
namespace {

constexpr uint32_t kUndefinedLength = 0xffffffff;
constexpr int kDeepestNesting = 64;  // real files nest a few levels; a crafted one must not overflow the stack

struct Damage {
  std::string problem;
};

std::string tagText(uint16_t group, uint16_t element) {
  char text[16];
  std::snprintf(text, sizeof text, "(%04X,%04X)", group, element);
  return text;
}

struct Encoding {
  bool explicitVr = true;
  bool littleEndian = true;
};

// Every value representation of PS3.5 6.2; GDCM asserts on others in the file meta information.
bool isKnownVr(std::string_view vr) {
  static constexpr std::string_view kKnown[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO",
                                                "LT", "OB", "OD", "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ",
                                                "SS", "ST", "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  return std::find(std::begin(kKnown), std::end(kKnown), vr) != std::end(kKnown);
}

// Values that carry a 4-byte length after two reserved bytes in explicit VR (PS3.5 7.1.2).
bool hasLongLength(std::string_view vr) {
  for (std::string_view longVr : {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"})
    if (vr == longVr) return true;
  return false;
}

class ElementWalk {
 public:
  ElementWalk(std::ifstream& file, uint64_t size) : file_(file), size_(size) {}

  uint64_t size() const { return size_; }

  // The bytes [at, at + count) of the file; a Damage when they are not all there.
  template <size_t N>
  std::array<uint8_t, N> bytesAt(uint64_t at, const char* what) {
    std::array<uint8_t, N> bytes{};
    if (at > size_ || size_ - at < N)
      throw Damage{std::string(what) + " at byte " + std::to_string(at) + " is cut off by the end of the file (" +
                   std::to_string(size_) + " bytes)"};
    file_.clear();
    file_.seekg(std::streamoff(at));
    file_.read(reinterpret_cast<char*>(bytes.data()), N);
    if (!file_) throw Damage{"cannot read byte " + std::to_string(at)};
    return bytes;
  }

  static uint16_t u16(const uint8_t* p, bool little) { return little ? uint16_t(p[0] | p[1] << 8) : uint16_t(p[1] | p[0] << 8); }
  static uint32_t u32(const uint8_t* p, bool little) {
    return little ? uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24
                  : uint32_t(p[3]) | uint32_t(p[2]) << 8 | uint32_t(p[1]) << 16 | uint32_t(p[0]) << 24;
  }

  // Walks the data set in [at, end). Inside an item of undefined length it stops after the item
  // delimiter and returns the offset past it; otherwise it returns `end`.
  uint64_t dataSet(uint64_t at, uint64_t end, Encoding encoding, bool inUndefinedItem, int depth) {
    if (depth == 0) topLevel_.clear(), recorded_.clear();
    if (depth > kDeepestNesting) throw Damage{"sequences nested more than " + std::to_string(kDeepestNesting) + " deep"};
    while (at < end) {
      const auto head = bytesAt<8>(at, "a data element");
      const uint16_t group = u16(head.data(), encoding.littleEndian);
      const uint16_t element = u16(head.data() + 2, encoding.littleEndian);
      if (group == 0xfffe) {
        if (element == 0xe00d && inUndefinedItem) return at + 8;
        throw Damage{"a sequence delimiter " + tagText(group, element) + " at byte " + std::to_string(at) +
                     " outside any sequence"};
      }
      if (depth == 0) topLevel_.push_back(uint32_t(group) << 16 | element);
      at = this->element(at, end, head, group, element, encoding, depth);
    }
    if (inUndefinedItem) throw Damage{"an item of undefined length is not closed before byte " + std::to_string(end)};
    return end;
  }

  // One data element starting at `at`; returns the offset after it.
  uint64_t element(uint64_t at, uint64_t end, const std::array<uint8_t, 8>& head, uint16_t group, uint16_t element,
                   Encoding encoding, int depth) {
    std::string vr;
    uint64_t headerSize = 8;
    uint32_t length = 0;
    if (encoding.explicitVr) {
      vr = std::string(reinterpret_cast<const char*>(head.data()) + 4, 2);
      if (!isKnownVr(vr))
        throw Damage{"data element " + tagText(group, element) + " at byte " + std::to_string(at) +
                     " has no known value representation (explicit VR expected)"};
      if (hasLongLength(vr)) {
        const auto longLength = bytesAt<4>(at + 8, "a data element's length");
        length = u32(longLength.data(), encoding.littleEndian);
        headerSize = 12;
      } else {
        length = u16(head.data() + 6, encoding.littleEndian);
      }
    } else {
      length = u32(head.data() + 4, encoding.littleEndian);
    }
    const uint64_t valueAt = at + headerSize;
    if (length == kUndefinedLength) {
      if (group == 0x7fe0 && element == 0x0010) return fragments(valueAt, end, encoding);
      if (encoding.explicitVr && vr != "SQ" && vr != "UN")
        throw Damage{"data element " + tagText(group, element) + " (" + vr + ") at byte " + std::to_string(at) +
                     " has an undefined length"};
      // An undefined-length UN holds its items in implicit VR little endian (PS3.5 6.2.2).
      Encoding nested = vr == "UN" ? Encoding{false, true} : encoding;
      return sequence(valueAt, end, nested, depth + 1, true);
    }
    if (valueAt > end || end - valueAt < length)
      throw Damage{"data element " + tagText(group, element) + " at byte " + std::to_string(at) + " claims " +
                   std::to_string(length) + " bytes, " + std::to_string(valueAt > end ? 0 : end - valueAt) +
                   " remain (truncated file?)"};
    if (vr == "SQ") sequence(valueAt, valueAt + length, encoding, depth + 1, false);
    if (depth == 0 && length <= 64 && isWatched(group, element)) {
      Recorded& recorded = recorded_[uint32_t(group) << 16 | element];
      recorded.vr = vr;
      recorded.value.resize(length);
      file_.clear();
      file_.seekg(std::streamoff(valueAt));
      file_.read(recorded.value.data(), std::streamsize(length));
      recorded.littleEndian = encoding.littleEndian;
    }
    return valueAt + length;
  }

  // Items up to the sequence delimiter (undefined length) or to `end` (a defined length).
  uint64_t sequence(uint64_t at, uint64_t end, Encoding encoding, int depth, bool undefinedLength) {
    if (depth > kDeepestNesting) throw Damage{"sequences nested more than " + std::to_string(kDeepestNesting) + " deep"};
    while (at < end) {
      const auto head = bytesAt<8>(at, "a sequence item");
      const uint16_t group = u16(head.data(), encoding.littleEndian);
      const uint16_t element = u16(head.data() + 2, encoding.littleEndian);
      const uint32_t length = u32(head.data() + 4, encoding.littleEndian);
      if (group == 0xfffe && element == 0xe0dd) return at + 8;
      if (group != 0xfffe || element != 0xe000)
        throw Damage{"expected a sequence item at byte " + std::to_string(at) + ", found " + tagText(group, element)};
      if (length == kUndefinedLength) {
        at = dataSet(at + 8, end, encoding, true, depth + 1);
        continue;
      }
      if (end - (at + 8) < length)
        throw Damage{"sequence item at byte " + std::to_string(at) + " claims " + std::to_string(length) + " bytes, " +
                     std::to_string(end - (at + 8)) + " remain (truncated file?)"};
      dataSet(at + 8, at + 8 + length, encoding, false, depth + 1);
      at += 8 + length;
    }
    if (undefinedLength) throw Damage{"a sequence of undefined length is not closed before byte " + std::to_string(end)};
    return end;
  }

  // Encapsulated (compressed) pixel data: the offset table and one item per fragment.
  uint64_t fragments(uint64_t at, uint64_t end, Encoding encoding) {
    while (true) {
      const auto head = bytesAt<8>(at, "a pixel data fragment");
      const uint16_t group = u16(head.data(), encoding.littleEndian);
      const uint16_t element = u16(head.data() + 2, encoding.littleEndian);
      const uint32_t length = u32(head.data() + 4, encoding.littleEndian);
      if (group == 0xfffe && element == 0xe0dd) return at + 8;
      if (group != 0xfffe || element != 0xe000)
        throw Damage{"expected a pixel data fragment at byte " + std::to_string(at) + ", found " + tagText(group, element)};
      if (length == kUndefinedLength || end - (at + 8) < length)
        throw Damage{"pixel data fragment at byte " + std::to_string(at) + " claims " +
                     (length == kUndefinedLength ? std::string("an undefined length") : std::to_string(length) + " bytes") +
                     ", " + std::to_string(end - (at + 8)) + " remain (truncated file?)"};
      at += 8 + length;
    }
  }

  // The file meta information (group 0002, always explicit VR little endian); returns the
  // offset after it and the data set's transfer syntax.
  uint64_t metaInformation(uint64_t at, std::string& transferSyntax) {
    const Encoding meta{true, true};
    while (at + 8 <= size_) {
      const auto head = bytesAt<8>(at, "a file meta element");
      const uint16_t group = u16(head.data(), true);
      if (group != 0x0002) break;
      const uint16_t element = u16(head.data() + 2, true);
      const uint64_t next = this->element(at, size_, head, group, element, meta, 0);
      if (element == 0x0010) {
        const uint64_t valueAt = next - u16(head.data() + 6, true);
        std::string value(size_t(next - valueAt), '\0');
        file_.clear();
        file_.seekg(std::streamoff(valueAt));
        file_.read(value.data(), std::streamsize(value.size()));
        while (!value.empty() && (value.back() == '\0' || value.back() == ' ')) value.pop_back();
        transferSyntax = value;
      }
      at = next;
    }
    return at;
  }

  // GDCM reads Number of Frames unchecked wherever a Frame Increment Pointer is present, and
  // aborts when it is missing.
  // Found by fuzzing: GDCM asserts on image pixel attributes it cannot use instead of failing
  // the read -- the checks here refuse those files first.
  void checkImageAttributes() const {
    auto has = [&](uint32_t tag) { return std::find(topLevel_.begin(), topLevel_.end(), tag) != topLevel_.end(); };
    if (has(0x00280009) && !has(0x00280008))
      throw Damage{"a Frame Increment Pointer (0028,0009) without Number of Frames (0028,0008)"};
    for (const auto& [tag, recorded] : recorded_) {
      const uint16_t group = uint16_t(tag >> 16), element = uint16_t(tag);
      if (group != 0x0028) continue;
      if (!recorded.vr.empty() && recorded.vr != "US")
        throw Damage{"data element " + tagText(group, element) + " has VR " + recorded.vr + ", DICOM says US"};
      if (recorded.value.size() != 2)
        throw Damage{"data element " + tagText(group, element) + " holds " + std::to_string(recorded.value.size()) +
                     " bytes, not one unsigned short"};
    }
    auto number = [&](uint32_t tag) -> std::optional<uint16_t> {
      auto found = recorded_.find(tag);
      if (found == recorded_.end()) return std::nullopt;
      return u16(reinterpret_cast<const uint8_t*>(found->second.value.data()), found->second.littleEndian);
    };
    if (auto samples = number(0x00280002); samples && (*samples < 1 || *samples > 4))
      throw Damage{std::to_string(*samples) + " samples per pixel (0028,0002); DICOM allows 1 to 4"};
    auto allocated = number(0x00280100), stored = number(0x00280101);
    if (stored && !allocated) throw Damage{"bits stored (0028,0101) without bits allocated (0028,0100)"};
    if (allocated && stored && *stored > *allocated)
      throw Damage{"bits stored (" + std::to_string(*stored) + ") exceed bits allocated (" + std::to_string(*allocated) + ")"};
    if (auto code = recorded_.find(0x00080010); code != recorded_.end()) {
      std::string text = code->second.value;
      while (!text.empty() && (text.back() == ' ' || text.back() == '\0')) text.pop_back();
      if (text != "ACR-NEMA 1.0" && text != "ACR-NEMA 2.0")
        throw Damage{"recognition code (0008,0010) \"" + text + "\" names no ACR-NEMA version"};
    }
  }

  static bool isWatched(uint16_t group, uint16_t element) {
    if (group == 0x0008 && element == 0x0010) return true;  // ACR-NEMA recognition code
    return group == 0x0028 && (element == 0x0002 || element == 0x0010 || element == 0x0011 || element == 0x0100 ||
                               element == 0x0101 || element == 0x0102 || element == 0x0103);
  }

 private:
  std::ifstream& file_;
  std::vector<uint32_t> topLevel_;  // tags of the outermost data set, in file order
  struct Recorded {
    std::string vr, value;
    bool littleEndian = true;
  };
  std::map<uint32_t, Recorded> recorded_;  // the values checkImageAttributes looks at
  uint64_t size_;
};

Encoding encodingOf(const std::string& transferSyntax) {
  if (transferSyntax == "1.2.840.10008.1.2") return {false, true};
  if (transferSyntax == "1.2.840.10008.1.2.2") return {true, false};
  return {true, true};
}

bool isDeflated(const std::string& transferSyntax) {
  return transferSyntax == "1.2.840.10008.1.2.1.99" || transferSyntax == "1.2.840.10008.1.2.4.95";
}

}  // namespace

DicomStructure checkDicomStructure(const std::filesystem::path& path) {
  DicomStructure result;
  std::error_code error;
  const uint64_t size = std::filesystem::file_size(path, error);
  std::ifstream file(path, std::ios::binary);
  if (error || !file) return result;
  ElementWalk walk(file, size);
  bool marked = false;
  if (size >= 132) {
    const auto magic = walk.bytesAt<4>(128, "the DICM marker");
    marked = std::string_view(reinterpret_cast<const char*>(magic.data()), 4) == "DICM";
  }
  try {
    uint64_t at = marked ? 132 : 0;
    std::string transferSyntax;
    at = walk.metaInformation(at, transferSyntax);
    if (at >= size) {
      if (!marked) return result;  // no data element at all
      throw Damage{"nothing follows the file meta information (truncated file?)"};
    }
    if (isDeflated(transferSyntax)) {
      result.verdict = DicomStructure::Verdict::Sound;  // the rest is a deflate stream GDCM inflates
      return result;
    }
    // The declared encoding first. Files that declare one encoding and use another exist (and
    // files without meta information declare none); GDCM reads them by trying the others, so a
    // file is damaged only when no encoding walks it to its end.
    std::vector<Encoding> encodings{encodingOf(transferSyntax)};
    for (Encoding other : {Encoding{false, true}, Encoding{true, true}, Encoding{true, false}})
      if (other.explicitVr != encodings[0].explicitVr || other.littleEndian != encodings[0].littleEndian)
        encodings.push_back(other);
    std::optional<Damage> first;
    for (const Encoding& encoding : encodings) {
      try {
        walk.dataSet(at, size, encoding, false, 0);
        walk.checkImageAttributes();
        result.verdict = DicomStructure::Verdict::Sound;
        return result;
      } catch (const Damage& damage) {
        if (!first) first = damage;
      }
    }
    throw *first;
  } catch (const Damage& damage) {
    result.verdict = marked ? DicomStructure::Verdict::Damaged : DicomStructure::Verdict::NotDicom;
    result.problem = damage.problem;
  }
  return result;
}

}  // namespace fathom
