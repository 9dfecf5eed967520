// Header-only reads of the sizes PCD, PLY and image files declare, compared
// with the file before PCL or OpenCV allocate what the header says. Each
// reads at most the header (a few kB), never the data.
#include "topopose/io/size_checks.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace topopose::io {

namespace {

// Headers longer than this are not headers: PCD and PLY headers we have
// seen are under 1 kB.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;

// LZF (PCD's binary_compressed) expands 3 bytes to at most 264: a block
// that claims to expand further is corrupt.
constexpr std::uintmax_t kMaxLzfExpansion = 100;

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The first `n` bytes of a file (fewer if it is shorter).
std::string readPrefix(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::string s(n, '\0');
  in.read(&s[0], static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

// The header lines of a PCD or PLY file, whose first bytes are `head`, up to
// and including the line whose first word is `last` ("DATA", "end_header");
// `data_offset` is where the data starts.
std::vector<std::vector<std::string>> headerLines(const std::string& path, const std::string& head,
                                                  const std::string& kind, const std::string& last,
                                                  std::uintmax_t& data_offset) {
  std::vector<std::vector<std::string>> lines;
  std::size_t pos = 0;
  while (pos < head.size()) {
    const std::size_t eol = head.find('\n', pos);
    if (eol == std::string::npos) break;
    std::istringstream ls(head.substr(pos, eol - pos));
    pos = eol + 1;
    std::vector<std::string> words;
    for (std::string w; ls >> w;) words.push_back(w);
    if (words.empty()) continue;
    lines.push_back(words);
    if (words[0] == last) {
      data_offset = pos;
      return lines;
    }
  }
  throw InputError(path + ": not a " + kind + " file (no \"" + last + "\" line in its first " +
                   std::to_string(std::min(head.size(), kMaxHeaderBytes)) + " bytes)");
}

// A non-negative integer of a header, or an error naming it.
std::uintmax_t headerCount(const std::string& path, const std::string& kind, const std::string& key,
                           const std::string& text) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(path + ": corrupt " + kind + " header: " + key +
                     " expects a non-negative integer, got \"" + text + "\"");
  return std::stoull(text);
}

// a * b, saturated (declared sizes can overflow 64 bits).
std::uintmax_t mul(std::uintmax_t a, std::uintmax_t b) {
  if (a != 0 && b > UINTMAX_MAX / a) return UINTMAX_MAX;
  return a * b;
}

std::uintmax_t add(std::uintmax_t a, std::uintmax_t b) {
  return b > UINTMAX_MAX - a ? UINTMAX_MAX : a + b;
}

std::string tooLarge(const std::string& path, const std::string& declared, std::uintmax_t needed,
                     std::uintmax_t available) {
  return path + ": " + declared + ", at least " + std::to_string(needed) +
         " bytes of data, but the file has " + std::to_string(available) +
         " after its header (a corrupt or truncated file)";
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}
std::uint32_t le32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at + 3])) << 24) | (std::uint32_t(std::uint8_t(s[at + 2])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 8) | std::uint32_t(std::uint8_t(s[at]));
}
std::uint32_t be16(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 8) | std::uint32_t(std::uint8_t(s[at + 1]));
}
std::uint32_t le16(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at + 1])) << 8) | std::uint32_t(std::uint8_t(s[at]));
}

// PCL's PCD reader does not stop at DATA: it reads on while a line begins
// like a header line (a comment or a prefix of the keys), and takes it as
// one. A FIELDS line there undoes the fields checked above and crashes the
// reader (found by fuzz_volume), so a header line after DATA is refused.
// Blank and comment lines are skipped as PCL skips them; the scan ends, as
// PCL's does, at the first other line (the data), or at the end of the
// header-sized prefix.
void checkNoPcdHeaderAfterData(const std::string& path, const std::string& head,
                               std::uintmax_t data_offset, const std::vector<std::string>& keys) {
  std::size_t pos = static_cast<std::size_t>(std::min<std::uintmax_t>(data_offset, head.size()));
  while (pos < head.size()) {
    const std::size_t eol = std::min(head.find('\n', pos), head.size());
    std::istringstream ls(head.substr(pos, eol - pos));
    pos = eol + 1;
    std::string first;
    if (!(ls >> first)) continue;
    if (first[0] == '#') continue;
    for (const auto& key : keys)
      if (first.compare(0, key.size(), key) == 0)
        throw InputError(path + ": corrupt PCD file: a " + key +
                         " line after DATA (the header ends at its DATA line)");
    return;
  }
}

// PCL's PCD reader splits a header line on space, tab and CR but finds its
// first word with a stream that also splits on the other control characters,
// and it ends the header at a line of blanks: on such lines the two readings
// (PCL's and ours) of a header differ. The header's lines before DATA are
// therefore printable ASCII, tabs and CRs only, and none is blank but empty.
void checkPcdHeaderText(const std::string& path, const std::string& head,
                        std::uintmax_t data_offset) {
  const std::size_t end = static_cast<std::size_t>(std::min<std::uintmax_t>(data_offset, head.size()));
  std::size_t line = 1, start = 0;
  for (std::size_t i = 0; i < end; ++i) {
    const auto c = static_cast<unsigned char>(head[i]);
    if (c == '\n') {
      const std::string text = head.substr(start, i - start);
      if (!text.empty() && text.find_first_not_of(" \t\r") == std::string::npos)
        throw InputError(path + ": corrupt PCD header: line " + std::to_string(line) +
                         " is blank (PCL's reader ends the header there, before DATA)");
      ++line;
      start = i + 1;
    } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw InputError(path + ": corrupt PCD header: line " + std::to_string(line) +
                       " holds the control character " + hex +
                       " (a header is printable text, spaces and tabs)");
    }
  }
}

}  // namespace

void checkPcdSizes(const std::string& path) {
  const std::uintmax_t file_size = fileSize(path);
  std::uintmax_t data_offset = 0;
  const std::string head = readPrefix(path, kMaxHeaderBytes);
  const auto lines = headerLines(path, head, "PCD", "DATA", data_offset);
  checkPcdHeaderText(path, head, data_offset);
  const std::string kind = "PCD";
  std::vector<std::uintmax_t> sizes, counts;
  std::vector<std::string> types, names;
  std::size_t fields = 0;
  std::optional<std::uintmax_t> width, height, points;
  std::string data;
  // Only the header lines of the format, each once, in the format's order
  // (COLUMNS is FIELDS' old name): PCL's reader crashes on an unknown line
  // before FIELDS (found by fuzz_pcd); it sizes the data when it reads
  // POINTS, from the fields described so far, and a second FIELDS or
  // COLUMNS line resets the fields' types and sizes, so a header out of
  // order is read otherwise than checked here (fuzz_volume: a SEGV inside
  // PCL's reader, and COLUMNS then FIELDS parsed on into gigabytes). The
  // PCD format gives this order:
  // https://pointclouds.org/documentation/tutorials/pcd_file_format.html
  static const std::vector<std::string> kKeys = {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE",
                                                 "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS",
                                                 "DATA"};
  static const std::string kOrder =
      "VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA";
  auto rank = [&](const std::string& key) {
    const auto r = std::find(kKeys.begin(), kKeys.end(), key) - kKeys.begin();
    return key == "COLUMNS" ? r - 1 : r;  // FIELDS' rank
  };
  std::vector<std::string> seen;
  for (const auto& l : lines) {
    const std::string& key = l[0];
    if (key[0] == '#') continue;
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end())
      throw InputError(path + ": corrupt PCD header: unknown line \"" + key.substr(0, 40) +
                       "\" (expected " + kOrder + ")");
    for (const auto& before : seen) {
      if (rank(before) == rank(key))
        throw InputError(path + ": corrupt PCD header: " +
                         (before == key ? key + " twice"
                                        : before + " and " + key +
                                              " (two lines naming the fields; COLUMNS is "
                                              "FIELDS' old name)"));
      if (rank(before) > rank(key))
        throw InputError(path + ": corrupt PCD header: " + before + " before " + key +
                         " (the format's order is " + kOrder + ")");
    }
    seen.push_back(key);
    if ((key == "SIZE" || key == "TYPE" || key == "COUNT") && fields == 0)
      throw InputError(path + ": corrupt PCD header: " + key + " before FIELDS");
    if (key == "FIELDS" || key == "COLUMNS") {
      fields = l.size() - 1;
      names.assign(l.begin() + 1, l.end());
    } else if (key == "SIZE" || key == "COUNT") {
      auto& out = key == "SIZE" ? sizes : counts;
      out.clear();
      for (std::size_t i = 1; i < l.size(); ++i) out.push_back(headerCount(path, kind, key, l[i]));
    } else if (key == "TYPE") {
      types.assign(l.begin() + 1, l.end());
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (l.size() != 2)
        throw InputError(path + ": corrupt PCD header: " + key + " expects one integer");
      const std::uintmax_t v = headerCount(path, kind, key, l[1]);
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "DATA") {
      data = l.size() >= 2 ? l[1] : "";
    }
  }
  checkNoPcdHeaderAfterData(path, head, data_offset, kKeys);
  if (fields == 0) throw InputError(path + ": not a PCD file (no FIELDS line)");
  if (sizes.size() != fields)
    throw InputError(path + ": corrupt PCD header: SIZE has " + std::to_string(sizes.size()) +
                     " values for " + std::to_string(fields) + " FIELDS");
  if (!counts.empty() && counts.size() != fields)
    throw InputError(path + ": corrupt PCD header: COUNT has " + std::to_string(counts.size()) +
                     " values for " + std::to_string(fields) + " FIELDS");
  if (types.size() != fields)
    throw InputError(path + ": corrupt PCD header: TYPE has " + std::to_string(types.size()) +
                     " values for " + std::to_string(fields) + " FIELDS");
  // Points need x, y and z of one value each: PCL's conversion reads out of
  // bounds when it cannot map them (found by fuzz_pcd: COUNT 2 for x).
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find(names.begin(), names.end(), axis);
    if (it == names.end())
      throw InputError(path + ": corrupt PCD header: no field " + axis + " (expected x, y and z)");
    const std::size_t i = static_cast<std::size_t>(it - names.begin());
    if (!counts.empty() && counts[i] != 1)
      throw InputError(path + ": corrupt PCD header: COUNT " + std::to_string(counts[i]) +
                       " for field " + axis + " (expected 1)");
  }
  std::uintmax_t values = 0, point_step = 0;
  for (std::size_t i = 0; i < fields; ++i) {
    // PCL's reader crashes on a field of COUNT 0 (found by fuzz_pcd).
    const std::uintmax_t c = counts.empty() ? 1 : counts[i];
    if (c == 0)
      throw InputError(path + ": corrupt PCD header: COUNT 0 for field " + std::to_string(i + 1) +
                       " (expected 1 or more values a field)");
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8)
      throw InputError(path + ": corrupt PCD header: SIZE " + std::to_string(sizes[i]) +
                       " (expected 1, 2, 4 or 8 bytes a value)");
    const bool valid_type = (types[i] == "F" && (sizes[i] == 4 || sizes[i] == 8)) ||
                            ((types[i] == "I" || types[i] == "U") && sizes[i] != 0);
    if (!valid_type)
      throw InputError(path + ": corrupt PCD header: TYPE " + types[i] + " with SIZE " +
                       std::to_string(sizes[i]) + " (expected F of 4 or 8 bytes, I or U)");
    values = add(values, c);
    point_step = add(point_step, mul(sizes[i], c));
  }
  // PCL's PointXYZ reads 32-bit floats only: another type is not mapped
  // (the coordinate would silently be 0), and the conversion that goes on
  // without it corrupted the heap (found by fuzz_pcd, PCL 1.13).
  for (const char* axis : {"x", "y", "z"}) {
    const auto i = static_cast<std::size_t>(std::find(names.begin(), names.end(), axis) - names.begin());
    if (types[i] != "F" || sizes[i] != 4)
      throw InputError(path + ": corrupt PCD header: field " + axis + " is TYPE " + types[i] +
                       " SIZE " + std::to_string(sizes[i]) +
                       " (expected F 4: x, y and z as 32-bit floats, as PCL's PointXYZ reads them)");
  }
  // WIDTH is required: without it PCL's conversion indexes an empty cloud
  // (found twice by fuzz_pcd, UBSan: reference binding to null pointer).
  // POINTS, when given, must be WIDTH x HEIGHT (HEIGHT 1 when absent).
  if (!width) throw InputError(path + ": corrupt PCD header: no WIDTH line (the number of points)");
  const std::uintmax_t n = mul(*width, height.value_or(1));
  // No points: PCL's conversion indexes the empty cloud all the same (fuzz_pcd, HEIGHT 0).
  if (n == 0) throw InputError(path + ": corrupt PCD header: WIDTH x HEIGHT is 0 (no points)");
  if (points && *points != n)
    throw InputError(path + ": corrupt PCD header: POINTS " + std::to_string(*points) +
                     " but WIDTH x HEIGHT is " + std::to_string(n));
  const std::string declared = "its header declares " + std::to_string(n) + " points of " +
                               std::to_string(point_step) + " bytes";
  const std::uintmax_t available = file_size - std::min(file_size, data_offset);
  if (data == "ascii") {
    // Every value is at least one character and a separator.
    const std::uintmax_t needed = mul(mul(n, values), 2);
    if (needed > add(available, 1)) throw InputError(tooLarge(path, declared, needed, available));
  } else if (data == "binary") {
    const std::uintmax_t needed = mul(n, point_step);
    if (needed > available) throw InputError(tooLarge(path, declared, needed, available));
  } else if (data == "binary_compressed") {
    const std::string head = readPrefix(path, static_cast<std::size_t>(data_offset) + 8);
    if (head.size() < data_offset + 8)
      throw InputError(tooLarge(path, declared + " (compressed)", 8, available));
    const std::uintmax_t compressed = le32(head, static_cast<std::size_t>(data_offset));
    const std::uintmax_t uncompressed = le32(head, static_cast<std::size_t>(data_offset) + 4);
    if (add(compressed, 8) > available)
      throw InputError(path + ": corrupt PCD file: a compressed block of " +
                       std::to_string(compressed) + " bytes, but the file has " +
                       std::to_string(available) + " after its header");
    if (uncompressed != mul(n, point_step))
      throw InputError(path + ": corrupt PCD file: " + declared + " (" +
                       std::to_string(mul(n, point_step)) + " bytes), but its compressed block " +
                       "holds " + std::to_string(uncompressed));
    if (uncompressed > mul(compressed, kMaxLzfExpansion))
      throw InputError(path + ": corrupt PCD file: " + std::to_string(compressed) +
                       " compressed bytes cannot hold the " + std::to_string(uncompressed) +
                       " its header declares");
  } else {
    throw InputError(path + ": corrupt PCD header: DATA \"" + data +
                     "\" (expected ascii, binary or binary_compressed)");
  }
}

void checkPlySizes(const std::string& path) {
  const std::uintmax_t file_size = fileSize(path);
  std::uintmax_t data_offset = 0;
  const auto lines =
      headerLines(path, readPrefix(path, kMaxHeaderBytes), "PLY", "end_header", data_offset);
  const std::string kind = "PLY";
  if (lines.front()[0] != "ply") throw InputError(path + ": not a PLY file (no \"ply\" first line)");
  auto typeSize = [&](const std::string& t) -> std::uintmax_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
      return 4;
    if (t == "double" || t == "float64") return 8;
    throw InputError(path + ": corrupt PLY header: unknown property type \"" + t + "\"");
  };
  std::string format;
  struct Element {
    std::string name;
    std::uintmax_t count = 0, min_bytes = 0, properties = 0;
  };
  std::vector<Element> elements;
  for (const auto& l : lines) {
    if (l[0] == "ply" || l[0] == "comment" || l[0] == "obj_info" || l[0] == "end_header") continue;
    if (l[0] == "format" && l.size() >= 2) {
      format = l[1];
    } else if (l[0] == "element") {
      if (l.size() != 3) throw InputError(path + ": corrupt PLY header: \"element NAME COUNT\" expected");
      elements.push_back({l[1], headerCount(path, kind, "element " + l[1], l[2]), 0, 0});
    } else if (l[0] == "property") {
      if (elements.empty())
        throw InputError(path + ": corrupt PLY header: a property before any element");
      Element& e = elements.back();
      ++e.properties;
      if (l.size() >= 2 && l[1] == "list") {
        // The smallest list is its length (0) alone.
        if (l.size() != 5) throw InputError(path + ": corrupt PLY header: \"property list T T NAME\" expected");
        e.min_bytes = add(e.min_bytes, typeSize(l[2]));
        (void)typeSize(l[3]);
      } else {
        if (l.size() != 3) throw InputError(path + ": corrupt PLY header: \"property TYPE NAME\" expected");
        e.min_bytes = add(e.min_bytes, typeSize(l[1]));
      }
    } else {
      // PCL's reader skips a line it does not know, and may then loop over
      // the elements of a property it never saw (fuzz_ply: a timeout).
      throw InputError(path + ": corrupt PLY header: unknown line \"" + l[0] +
                       "\" (expected format, element, property, comment or obj_info)");
    }
  }
  // An element without properties is COUNT empty records that PCL visits one
  // by one, whatever COUNT says (fuzz_ply: 4.4e18 of them).
  for (const Element& e : elements)
    if (e.count > 0 && e.properties == 0)
      throw InputError(path + ": corrupt PLY header: element " + e.name + " declares " +
                       std::to_string(e.count) + " records but no property");
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    throw InputError(path + ": corrupt PLY header: format \"" + format +
                     "\" (expected ascii, binary_little_endian or binary_big_endian)");
  // No vertex: PCL's conversion indexes the empty cloud (fuzz_ply, "element vertex 0").
  const auto vertex = std::find_if(elements.begin(), elements.end(),
                                   [](const Element& e) { return e.name == "vertex"; });
  if (vertex == elements.end() || vertex->count == 0)
    throw InputError(path + ": corrupt PLY header: no vertex (expected \"element vertex N\", N >= 1)");
  std::uintmax_t needed = 0;
  std::string declared;
  for (const Element& e : elements) {
    // ascii: a property is at least one character and a separator.
    needed = add(needed, mul(e.count, ascii ? mul(e.properties, 2) : e.min_bytes));
    declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
  }
  const std::uintmax_t available = file_size - std::min(file_size, data_offset);
  if (needed > (ascii ? add(available, 1) : available))
    throw InputError(tooLarge(path, "its header declares " + declared, needed, available));
}

void checkCloudSizes(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd") checkPcdSizes(path);
  if (ext == ".ply") checkPlySizes(path);
}

std::optional<ImageSize> probeImageSize(const std::string& path) {
  const std::uintmax_t file_size = fileSize(path);
  const std::string h = readPrefix(path, 4096);
  auto truncated = [&](const std::string& format) {
    return InputError(path + ": truncated or corrupt " + format + " header");
  };
  auto checked = [&](std::uintmax_t w, std::uintmax_t hgt, const std::string& format) {
    if (w == 0 || hgt == 0 || w > 0x7fffffff || hgt > 0x7fffffff)
      throw InputError(path + ": corrupt " + format + " header (size " + std::to_string(w) + "x" +
                       std::to_string(hgt) + ")");
    return ImageSize{static_cast<int>(w), static_cast<int>(hgt)};
  };
  // PNG: the IHDR chunk comes first.
  if (h.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0) {
    if (h.size() < 24 || h.compare(12, 4, "IHDR") != 0) throw truncated("PNG");
    return checked(be32(h, 16), be32(h, 20), "PNG");
  }
  // JPEG: segments up to the first start-of-frame marker.
  if (h.size() >= 3 && std::uint8_t(h[0]) == 0xFF && std::uint8_t(h[1]) == 0xD8) {
    std::ifstream in(path, std::ios::binary);
    std::uintmax_t pos = 2;
    std::string seg(9, '\0');
    for (int segments = 0; pos + 4 <= file_size && segments < 100000; ++segments) {
      in.seekg(static_cast<std::streamoff>(pos));
      in.read(&seg[0], 9);
      const auto got = static_cast<std::size_t>(in.gcount());
      if (got < 4 || std::uint8_t(seg[0]) != 0xFF) throw truncated("JPEG");
      const std::uint8_t marker = std::uint8_t(seg[1]);
      if (marker == 0xFF) {  // fill byte
        ++pos;
        continue;
      }
      if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
        pos += 2;
        continue;
      }
      const std::uint32_t len = be16(seg, 2);
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
                       marker != 0xCC;
      if (sof) {
        if (got < 9 || len < 7) throw truncated("JPEG");
        return checked(be16(seg, 7), be16(seg, 5), "JPEG");
      }
      if (marker == 0xD9 || marker == 0xDA || len < 2) break;  // end, or scan data before a frame
      pos += 2 + len;
    }
    throw InputError(path + ": corrupt JPEG file (no frame header before its data)");
  }
  // BMP: the DIB header after the 14-byte file header.
  if (h.compare(0, 2, "BM") == 0) {
    if (h.size() < 26) throw truncated("BMP");
    if (le32(h, 14) == 12) return checked(le16(h, 18), le16(h, 20), "BMP");
    const auto w = static_cast<std::int32_t>(le32(h, 18));
    const auto hgt = static_cast<std::int32_t>(le32(h, 22));
    return checked(static_cast<std::uintmax_t>(std::abs(static_cast<std::int64_t>(w))),
                   static_cast<std::uintmax_t>(std::abs(static_cast<std::int64_t>(hgt))), "BMP");
  }
  // PNM (P1..P6, and PFM: PF, Pf): width and height in ASCII after the magic,
  // with comments; PAM (P7): WIDTH and HEIGHT lines.
  if (h.size() >= 2 && h[0] == 'P' && std::strchr("123456Ff7", h[1]) != nullptr) {
    // Width and height are the first two words (P7: up to ENDHDR); the
    // binary data after them is not read.
    const bool pam = h[1] == '7';
    std::vector<std::string> words;
    std::string w;
    for (std::size_t i = 2; i < h.size() && words.size() < (pam ? 64u : 2u); ++i) {
      if (pam && !words.empty() && words.back() == "ENDHDR") break;
      const char c = h[i];
      if (c == '#') {
        while (i < h.size() && h[i] != '\n') ++i;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        if (!w.empty()) words.push_back(w), w.clear();
      } else {
        w += c;
        if (w.size() > 32) throw truncated("PNM");
      }
    }
    auto number = [&](const std::string& s) {
      if (s.empty() || s.size() > 10 || s.find_first_not_of("0123456789") != std::string::npos)
        throw truncated("PNM");
      return std::stoull(s);
    };
    if (pam) {
      std::uintmax_t width = 0, height = 0;
      for (std::size_t i = 0; i + 1 < words.size() && words[i] != "ENDHDR"; ++i) {
        if (words[i] == "WIDTH") width = number(words[i + 1]);
        if (words[i] == "HEIGHT") height = number(words[i + 1]);
      }
      return checked(width, height, "PAM");
    }
    if (words.size() < 2) throw truncated("PNM");
    return checked(number(words[0]), number(words[1]), "PNM");
  }
  // TIFF: ImageWidth (256) and ImageLength (257) in the first IFD.
  if (h.compare(0, 4, "II*\0", 4) == 0 || h.compare(0, 4, "MM\0*", 4) == 0) {
    const bool le = h[0] == 'I';
    auto u16 = [&](const std::string& s, std::size_t at) { return le ? le16(s, at) : be16(s, at); };
    auto u32 = [&](const std::string& s, std::size_t at) { return le ? le32(s, at) : be32(s, at); };
    if (h.size() < 8) throw truncated("TIFF");
    const std::uint32_t ifd = u32(h, 4);
    std::ifstream in(path, std::ios::binary);
    std::string buf(2, '\0');
    in.seekg(ifd);
    if (!in.read(&buf[0], 2)) throw truncated("TIFF");
    const std::uint32_t n = u16(buf, 0);
    buf.assign(std::size_t(n) * 12, '\0');
    if (n == 0 || !in.read(&buf[0], static_cast<std::streamsize>(buf.size()))) throw truncated("TIFF");
    std::uintmax_t width = 0, height = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::size_t e = std::size_t(i) * 12;
      const std::uint32_t tag = u16(buf, e), type = u16(buf, e + 2);
      if (tag != 256 && tag != 257) continue;
      const std::uint32_t v = type == 3 ? u16(buf, e + 8) : u32(buf, e + 8);
      (tag == 256 ? width : height) = v;
    }
    return checked(width, height, "TIFF");
  }
  // WebP: the first chunk of the RIFF container.
  if (h.size() >= 16 && h.compare(0, 4, "RIFF") == 0 && h.compare(8, 4, "WEBP") == 0) {
    if (h.size() < 31) throw truncated("WebP");
    const std::string chunk = h.substr(12, 4);
    if (chunk == "VP8 ") {
      if (std::uint8_t(h[23]) != 0x9d || std::uint8_t(h[24]) != 0x01 || std::uint8_t(h[25]) != 0x2a)
        throw truncated("WebP");
      return checked(le16(h, 26) & 0x3fff, le16(h, 28) & 0x3fff, "WebP");
    }
    if (chunk == "VP8L") {
      if (std::uint8_t(h[20]) != 0x2f) throw truncated("WebP");
      const std::uint32_t bits = le32(h, 21);
      return checked((bits & 0x3fff) + 1, ((bits >> 14) & 0x3fff) + 1, "WebP");
    }
    if (chunk == "VP8X") {
      auto le24 = [&](std::size_t at) { return le32(h, at) & 0xffffff; };
      return checked(le24(24) + 1, le24(27) + 1, "WebP");
    }
    throw truncated("WebP");
  }
  // Sun raster: magic, width, height (big-endian).
  if (h.size() >= 12 && be32(h, 0) == 0x59a66a95u) return checked(be32(h, 4), be32(h, 8), "Sun raster");
  // Radiance HDR: header lines, an empty line, then "-Y height +X width".
  if (h.compare(0, 2, "#?") == 0) {
    const std::size_t blank = h.find("\n\n");
    if (blank == std::string::npos) throw truncated("Radiance HDR");
    std::istringstream res(h.substr(blank + 2, h.find('\n', blank + 2) - blank - 2));
    std::string ya, xa;
    std::uintmax_t a = 0, b = 0;
    if (!(res >> ya >> a >> xa >> b) || ya.size() != 2 || xa.size() != 2 || ya[1] != 'Y' ||
        xa[1] != 'X')
      throw truncated("Radiance HDR");
    return checked(b, a, "Radiance HDR");
  }
  return std::nullopt;
}

}  // namespace topopose::io
