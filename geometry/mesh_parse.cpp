#include "geometry/mesh_parse.hpp"
#include "geometry/mesh.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "core/error.hpp"

namespace cfplan::geometry {
namespace {

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& what) {
  throw InputError(name + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

std::string quoted(std::string_view s) {
  std::string out(s.substr(0, 40));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return "'" + out + (s.size() > 40 ? "...'" : "'");
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

/// Whitespace-separated tokens with line numbers; `comment` starts a comment to the end of
/// the line (0: none).
class Tokens {
 public:
  Tokens(std::string_view text, char comment, std::size_t pos = 0, std::size_t line = 1)
      : text_(text), pos_(pos), line_(line), comment_(comment) {}

  /// The next token, across lines; empty at the end of the text.
  std::string_view next() {
    skip(true);
    return take();
  }
  /// The next token on the current line; empty at its end.
  std::string_view nextOnLine() {
    skip(false);
    return take();
  }
  void skipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  std::size_t line() const { return line_; }
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  void skip(bool cross_lines) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        if (!cross_lines) return;
        ++line_;
        ++pos_;
      } else if (isSpace(c)) {
        ++pos_;
      } else if (comment_ != 0 && c == comment_) {
        skipLine();
      } else {
        return;
      }
    }
  }
  std::string_view take() {
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_]) && !(comment_ != 0 && text_[pos_] == comment_)) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  std::string_view text_;
  std::size_t pos_;
  std::size_t line_;
  char comment_;
};

std::optional<double> toDouble(std::string_view tok) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || ptr != tok.data() + tok.size() || tok.empty()) return std::nullopt;
  return v;
}

std::optional<long long> toInteger(std::string_view tok) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || ptr != tok.data() + tok.size() || tok.empty()) return std::nullopt;
  return v;
}

double number(Tokens& t, const std::string& name, const char* what) {
  const std::string_view tok = t.next();
  if (tok.empty()) fail(name, t.line(), std::string("file ends where ") + what + " was expected");
  const auto v = toDouble(tok);
  if (!v) fail(name, t.line(), std::string("expected ") + what + ", got " + quoted(tok));
  return *v;
}

/// A count from the file, bounded by the bytes left: each counted item takes at least
/// `min_bytes` of them, so a larger count is a lie about the file and nothing is allocated.
std::size_t boundedCount(long long count, std::size_t bytes_left, std::size_t min_bytes, const std::string& name,
                         std::size_t line, const std::string& what) {
  if (count < 0) fail(name, line, what + " " + std::to_string(count) + " is negative");
  const auto c = static_cast<unsigned long long>(count);
  if (min_bytes > 0 && c > bytes_left / min_bytes) {
    fail(name, line,
         what + " " + std::to_string(c) + " needs at least " + std::to_string(min_bytes) + " bytes each, but only " +
             std::to_string(bytes_left) + " bytes follow");
  }
  return static_cast<std::size_t>(c);
}

void checkPolygon(const std::vector<std::size_t>& poly, std::size_t vertices, const std::string& name, std::size_t line,
                  const std::string& which) {
  if (poly.size() < 3) fail(name, line, which + " has " + std::to_string(poly.size()) + " corners, expected at least 3");
  for (std::size_t i : poly) {
    if (i >= vertices) {
      fail(name, line,
           which + ": vertex index " + std::to_string(i) + " is out of range (the file has " + std::to_string(vertices) +
               " vertices, indices 0.." + (vertices > 0 ? std::to_string(vertices - 1) : std::string("none")) + ")");
    }
  }
}

// ---------------------------------------------------------------------------------- STL

template <class T>
T loadLittle(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    std::reverse(b, b + sizeof(T));
  }
  return v;
}

PolygonSoup parseBinaryStl(std::string_view bytes, const std::string& name) {
  const auto count = loadLittle<std::uint32_t>(bytes.data() + 80);
  const std::uint64_t expected = 84 + 50 * std::uint64_t{count};
  if (expected != bytes.size()) {
    fail(name, 0,
         "binary STL header says " + std::to_string(count) + " triangles, which take " + std::to_string(expected) +
             " bytes (84 + 50 per triangle), but the file has " + std::to_string(bytes.size()) + " bytes");
  }
  PolygonSoup soup;
  soup.points.reserve(3 * std::size_t{count});
  soup.polygons.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const char* tri = bytes.data() + 84 + 50 * k + 12;  // after the normal
    std::vector<std::size_t> poly;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d p;
      for (int d = 0; d < 3; ++d) p[d] = loadLittle<float>(tri + 12 * c + 4 * d);
      poly.push_back(soup.points.size());
      soup.points.push_back(p);
    }
    soup.polygons.push_back(std::move(poly));
  }
  return soup;
}

PolygonSoup parseAsciiStl(std::string_view bytes, const std::string& name) {
  Tokens t(bytes, 0);
  if (t.next() != "solid") fail(name, t.line(), "not an STL file: expected 'solid' or an 84-byte binary header");
  t.skipLine();  // the solid's name
  PolygonSoup soup;
  std::vector<std::size_t> poly;
  bool in_facet = false;
  std::size_t facet_line = 0;
  for (std::string_view tok = t.next(); !tok.empty(); tok = t.next()) {
    if (tok == "facet") {
      if (in_facet) fail(name, t.line(), "'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      facet_line = t.line();
      poly.clear();
      if (t.next() != "normal") fail(name, t.line(), "expected 'facet normal nx ny nz'");
      for (int d = 0; d < 3; ++d) number(t, name, "a normal coordinate");  // recomputed from the corners
    } else if (tok == "vertex") {
      if (!in_facet) fail(name, t.line(), "'vertex' outside a facet");
      Eigen::Vector3d p;
      for (int d = 0; d < 3; ++d) p[d] = number(t, name, "a vertex coordinate");
      poly.push_back(soup.points.size());
      soup.points.push_back(p);
    } else if (tok == "endfacet") {
      if (!in_facet) fail(name, t.line(), "'endfacet' without 'facet'");
      checkPolygon(poly, soup.points.size(), name, facet_line, "facet");
      soup.polygons.push_back(poly);
      in_facet = false;
    } else if (tok == "outer" || tok == "loop" || tok == "endloop") {
      // structure only
    } else if (tok == "endsolid") {
      if (in_facet) fail(name, t.line(), "'endsolid' inside a facet");
      t.skipLine();
      // Several solids may follow one another.
      std::string_view more = t.next();
      if (more.empty()) return soup;
      if (more != "solid") fail(name, t.line(), "unexpected " + quoted(more) + " after 'endsolid'");
      t.skipLine();
    } else {
      fail(name, t.line(), "unexpected " + quoted(tok) + " in an ASCII STL file");
    }
  }
  fail(name, t.line(), "file ends before 'endsolid'");
}

PolygonSoup parseStl(std::string_view bytes, const std::string& name) {
  // Binary when the header's count matches the size (binary headers may begin with
  // "solid" too); ASCII when it begins with "solid"; else binary with a wrong count.
  if (bytes.size() >= 84) {
    const auto count = loadLittle<std::uint32_t>(bytes.data() + 80);
    if (84 + 50 * std::uint64_t{count} == bytes.size()) return parseBinaryStl(bytes, name);
  }
  Tokens probe(bytes, 0);
  // A NUL byte is binary: a binary header may begin with "solid" too, and its wrong count
  // is the useful message, not a stray token of an ASCII parse.
  const bool has_nul = bytes.find('\0') != std::string_view::npos;
  if (probe.next() == "solid" && (!has_nul || bytes.size() < 84)) return parseAsciiStl(bytes, name);
  if (bytes.size() < 84) {
    fail(name, 0, "not an STL file: " + std::to_string(bytes.size()) + " bytes, shorter than a binary STL header (84 bytes), and no 'solid'");
  }
  return parseBinaryStl(bytes, name);
}

// ---------------------------------------------------------------------------------- OBJ

PolygonSoup parseObj(std::string_view bytes, const std::string& name) {
  PolygonSoup soup;
  struct Face {
    std::vector<long long> raw;  // 1-based, or negative (relative to the vertices so far)
    std::size_t vertices_so_far;
    std::size_t line;
  };
  std::vector<Face> faces;
  Tokens t(bytes, '#');
  for (std::string_view tok = t.next(); !tok.empty(); tok = t.next()) {
    const std::size_t line = t.line();
    if (tok == "v") {
      Eigen::Vector3d p;
      for (int d = 0; d < 3; ++d) {
        const std::string_view c = t.nextOnLine();
        const auto v = toDouble(c);
        if (!v) fail(name, line, "v: expected 3 coordinates, got " + (c.empty() ? std::string("fewer") : quoted(c)));
        p[d] = *v;
      }
      soup.points.push_back(p);
    } else if (tok == "f") {
      Face f{{}, soup.points.size(), line};
      for (std::string_view c = t.nextOnLine(); !c.empty(); c = t.nextOnLine()) {
        const auto idx = toInteger(c.substr(0, c.find('/')));  // v, v/vt, v//vn, v/vt/vn
        if (!idx) fail(name, line, "f: expected vertex indices, got " + quoted(c));
        if (*idx == 0) fail(name, line, "f: vertex index 0 (OBJ indices start at 1)");
        f.raw.push_back(*idx);
      }
      if (f.raw.size() < 3) fail(name, line, "f: " + std::to_string(f.raw.size()) + " corners, expected at least 3");
      faces.push_back(std::move(f));
    }
    // vt, vn, g, o, s, l, p, usemtl, mtllib, ...: not geometry we use.
    t.skipLine();
  }
  const std::size_t n = soup.points.size();
  soup.polygons.reserve(faces.size());
  for (const Face& f : faces) {
    std::vector<std::size_t> poly;
    poly.reserve(f.raw.size());
    for (long long r : f.raw) {
      // Negative indices count back from the last vertex defined before the face.
      const long long i = r > 0 ? r - 1 : static_cast<long long>(f.vertices_so_far) + r;
      if (i < 0 || static_cast<unsigned long long>(i) >= n) {
        fail(name, f.line,
             "f: vertex index " + std::to_string(r) + " is out of range (the file has " + std::to_string(n) +
                 " vertices, indices 1.." + std::to_string(n) + " or negative from the last one)");
      }
      poly.push_back(static_cast<std::size_t>(i));
    }
    soup.polygons.push_back(std::move(poly));
  }
  return soup;
}

// ---------------------------------------------------------------------------------- OFF

PolygonSoup parseOff(std::string_view bytes, const std::string& name) {
  Tokens t(bytes, '#');
  const std::string_view magic = t.next();
  // OFF with optional ST (texture), C (colour), N (normal) prefixes; 4OFF/nOFF (other
  // dimensions) and binary OFF are not meshes we can use.
  const bool is_off = magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF" &&
                      magic.substr(0, magic.size() - 3).find_first_not_of("STCN") == std::string_view::npos;
  if (!is_off) fail(name, t.line(), "not an OFF file: expected 'OFF' first, got " + quoted(magic));
  const std::size_t header_line = t.line();
  std::string_view first = t.nextOnLine();
  if (first == "BINARY") fail(name, header_line, "binary OFF is not supported; write it as text");
  if (first.empty()) first = t.next();
  const auto nv = toInteger(first);
  const std::string_view second = t.next();
  const auto nf = toInteger(second);
  const std::string_view third = t.next();
  if (!nv || !nf || !toInteger(third)) fail(name, t.line(), "expected the counts 'vertices faces edges' after " + quoted(magic));
  // A vertex is at least "0 0 0\n" (6 bytes), a face at least "3 0 0 0\n" (8 bytes).
  const std::size_t vertices = boundedCount(*nv, t.remaining(), 6, name, t.line(), "vertex count");
  const std::size_t face_count = boundedCount(*nf, t.remaining(), 8, name, t.line(), "face count");
  const bool extra_vertex_data = magic != "OFF";
  PolygonSoup soup;
  soup.points.reserve(vertices);
  for (std::size_t i = 0; i < vertices; ++i) {
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) p[d] = number(t, name, "a vertex coordinate");
    if (extra_vertex_data) t.skipLine();  // colour, normal, texture coordinates
    soup.points.push_back(p);
  }
  soup.polygons.reserve(face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    const std::string_view k_tok = t.next();
    const std::size_t line = t.line();
    if (k_tok.empty()) fail(name, line, "file ends after " + std::to_string(f) + " of " + std::to_string(face_count) + " faces");
    const auto k = toInteger(k_tok);
    if (!k) fail(name, line, "face " + std::to_string(f) + ": expected its corner count, got " + quoted(k_tok));
    const std::size_t corners = boundedCount(*k, t.remaining(), 2, name, line, "face " + std::to_string(f) + ": corner count");
    std::vector<std::size_t> poly;
    poly.reserve(corners);
    for (std::size_t c = 0; c < corners; ++c) {
      const std::string_view tok = t.next();
      const auto i = toInteger(tok);
      if (!i) fail(name, t.line(), "face " + std::to_string(f) + ": expected a vertex index, got " + (tok.empty() ? std::string("the end of the file") : quoted(tok)));
      if (*i < 0) fail(name, t.line(), "face " + std::to_string(f) + ": vertex index " + std::to_string(*i) + " is negative");
      poly.push_back(static_cast<std::size_t>(*i));
    }
    t.skipLine();  // an optional face colour
    checkPolygon(poly, soup.points.size(), name, line, "face " + std::to_string(f));
    soup.polygons.push_back(std::move(poly));
  }
  return soup;
}

// ---------------------------------------------------------------------------------- PLY

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> plyType(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::kInt8;
  if (s == "uchar" || s == "uint8") return PlyType::kUint8;
  if (s == "short" || s == "int16") return PlyType::kInt16;
  if (s == "ushort" || s == "uint16") return PlyType::kUint16;
  if (s == "int" || s == "int32") return PlyType::kInt32;
  if (s == "uint" || s == "uint32") return PlyType::kUint32;
  if (s == "float" || s == "float32") return PlyType::kFloat32;
  if (s == "double" || s == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

std::size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8: return 1;
    case PlyType::kInt16:
    case PlyType::kUint16: return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 1;
}

bool plyIntegral(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::kUint8;
  PlyType type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kLittle, kBig };

/// Reads the body value by value, ASCII or binary, with bounds checks.
class PlyBody {
 public:
  PlyBody(std::string_view bytes, std::size_t offset, std::size_t line, PlyFormat format, const std::string& name)
      : bytes_(bytes), pos_(offset), format_(format), name_(name), tokens_(bytes, 0, offset, line) {}

  std::size_t remaining() const { return format_ == PlyFormat::kAscii ? tokens_.remaining() : bytes_.size() - pos_; }

  double read(PlyType t, const std::string& what) {
    if (format_ == PlyFormat::kAscii) {
      const std::string_view tok = tokens_.next();
      if (tok.empty()) fail(name_, tokens_.line(), "file ends where " + what + " was expected");
      if (plyIntegral(t)) {
        const auto v = toInteger(tok);
        if (!v) fail(name_, tokens_.line(), what + ": expected an integer, got " + quoted(tok));
        return static_cast<double>(*v);
      }
      const auto v = toDouble(tok);
      if (!v) fail(name_, tokens_.line(), what + ": expected a number, got " + quoted(tok));
      return *v;
    }
    const std::size_t n = plySize(t);
    if (bytes_.size() - pos_ < n) {
      fail(name_, 0, "file ends at byte " + std::to_string(bytes_.size()) + " where " + what + " was expected");
    }
    std::array<char, 8> b{};
    std::memcpy(b.data(), bytes_.data() + pos_, n);
    if ((format_ == PlyFormat::kBig) == (std::endian::native == std::endian::little)) std::reverse(b.begin(), b.begin() + n);
    pos_ += n;
    switch (t) {
      case PlyType::kInt8: return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case PlyType::kUint8: return static_cast<double>(static_cast<std::uint8_t>(b[0]));
      case PlyType::kInt16: return load<std::int16_t>(b);
      case PlyType::kUint16: return load<std::uint16_t>(b);
      case PlyType::kInt32: return load<std::int32_t>(b);
      case PlyType::kUint32: return load<std::uint32_t>(b);
      case PlyType::kFloat32: return load<float>(b);
      case PlyType::kFloat64: return load<double>(b);
    }
    return 0;
  }
  std::size_t line() const { return format_ == PlyFormat::kAscii ? tokens_.line() : 0; }
  std::size_t offset() const { return pos_; }
  bool ascii() const { return format_ == PlyFormat::kAscii; }

 private:
  template <class T>
  static double load(const std::array<char, 8>& b) {
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return static_cast<double>(v);
  }

  std::string_view bytes_;
  std::size_t pos_;
  PlyFormat format_;
  const std::string& name_;
  Tokens tokens_;
};

PolygonSoup parsePly(std::string_view bytes, const std::string& name) {
  // Header: line by line up to end_header.
  std::size_t pos = 0;
  std::size_t line = 0;
  auto nextLine = [&]() -> std::optional<std::string_view> {
    if (pos >= bytes.size()) return std::nullopt;
    const std::size_t end = bytes.find('\n', pos);
    const std::size_t stop = end == std::string_view::npos ? bytes.size() : end;
    std::string_view l = bytes.substr(pos, stop - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    pos = end == std::string_view::npos ? bytes.size() : end + 1;
    ++line;
    return l;
  };
  const auto magic = nextLine();
  if (!magic || *magic != "ply") fail(name, 1, "not a PLY file: the first line must be 'ply'");
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (const auto l = nextLine()) {
    Tokens t(*l, 0);
    const std::string_view key = t.next();
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      const std::string_view f = t.next();
      if (f == "ascii") format = PlyFormat::kAscii;
      else if (f == "binary_little_endian") format = PlyFormat::kLittle;
      else if (f == "binary_big_endian") format = PlyFormat::kBig;
      else fail(name, line, "unknown PLY format " + quoted(f) + ", expected ascii, binary_little_endian or binary_big_endian");
      if (t.next() != "1.0") fail(name, line, "unsupported PLY version, expected 1.0");
    } else if (key == "element") {
      PlyElement e;
      e.name = std::string(t.next());
      const std::string_view c = t.next();
      const auto count = toInteger(c);
      if (e.name.empty() || !count) fail(name, line, "expected 'element NAME COUNT', got " + quoted(*l));
      if (*count < 0) fail(name, line, "element " + e.name + ": count " + std::to_string(*count) + " is negative");
      e.count = static_cast<std::size_t>(*count);  // bounded by the body's size once the properties are known
      e.line = line;
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) fail(name, line, "'property' before any 'element'");
      PlyProperty p;
      std::string_view type = t.next();
      if (type == "list") {
        p.list = true;
        const auto ct = plyType(t.next());
        const auto it = plyType(t.next());
        if (!ct || !it || !plyIntegral(*ct)) fail(name, line, "expected 'property list COUNT_TYPE TYPE NAME' with an integer count type");
        p.count_type = *ct;
        p.type = *it;
      } else {
        const auto pt = plyType(type);
        if (!pt) fail(name, line, "unknown property type " + quoted(type));
        p.type = *pt;
      }
      p.name = std::string(t.next());
      if (p.name.empty()) fail(name, line, "property without a name");
      elements.back().properties.push_back(std::move(p));
    } else {
      fail(name, line, "unknown PLY header line " + quoted(*l) + " (expected format, element, property, comment or end_header)");
    }
  }
  if (!ended) fail(name, line, "the PLY header has no 'end_header'");
  if (!format) fail(name, line, "the PLY header has no 'format' line");

  PlyBody body(bytes, pos, line + 1, *format, name);
  PolygonSoup soup;
  bool have_vertices = false;
  struct Face {
    std::vector<std::size_t> corners;
    std::size_t line;
    std::size_t index;
  };
  std::vector<Face> faces;
  for (const PlyElement& e : elements) {
    // Every element takes at least this many bytes (ASCII: a digit and a separator per value).
    std::size_t min_bytes = 0;
    for (const PlyProperty& p : e.properties) min_bytes += body.ascii() ? 2 : plySize(p.list ? p.count_type : p.type);
    const std::size_t count =
        boundedCount(static_cast<long long>(std::min<std::size_t>(e.count, std::numeric_limits<long long>::max())),
                     body.remaining() + (body.ascii() ? 1 : 0), std::max<std::size_t>(min_bytes, 1), name, e.line,
                     "element " + e.name + ": count");
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int indices = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (is_vertex && !p.list && (p.name == "x" || p.name == "y" || p.name == "z")) xyz[p.name[0] - 'x'] = static_cast<int>(k);
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = static_cast<int>(k);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)) fail(name, e.line, "element vertex: needs properties x, y and z");
    if (is_face && indices < 0) {
      fail(name, e.line, "element face: needs a list property vertex_indices (or vertex_index) of integers");
    }
    if (is_face && !plyIntegral(e.properties[static_cast<std::size_t>(indices)].type)) {
      fail(name, e.line, "element face: vertex_indices must be integers");
    }
    if (is_vertex) {
      have_vertices = true;
      soup.points.reserve(count);
    }
    if (is_face) faces.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      Face face{{}, body.line(), i};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& prop = e.properties[k];
        const std::string what = e.name + " " + std::to_string(i) + " " + prop.name;
        if (!prop.list) {
          const double v = body.read(prop.type, what);
          for (int d = 0; d < 3; ++d) {
            if (is_vertex && xyz[d] == static_cast<int>(k)) p[d] = v;
          }
          continue;
        }
        const double n = body.read(prop.count_type, what + " count");
        const std::size_t item_bytes = body.ascii() ? 1 : plySize(prop.type);
        const std::size_t items = boundedCount(static_cast<long long>(n), body.remaining() + (body.ascii() ? 1 : 0), item_bytes,
                                               name, body.line(), what + ": list count");
        const bool keep = is_face && static_cast<int>(k) == indices;
        if (keep) face.line = body.line();  // the line of the list's count
        if (keep) face.corners.reserve(items);
        for (std::size_t j = 0; j < items; ++j) {
          const double v = body.read(prop.type, what);
          if (!keep) continue;
          if (v < 0) fail(name, body.line(), "face " + std::to_string(i) + ": vertex index " + std::to_string(static_cast<long long>(v)) + " is negative");
          face.corners.push_back(static_cast<std::size_t>(v));
        }
      }
      if (is_vertex) soup.points.push_back(p);
      if (is_face) faces.push_back(std::move(face));
    }
  }
  if (!have_vertices) fail(name, 0, "the PLY file has no 'element vertex'");
  soup.polygons.reserve(faces.size());
  for (Face& f : faces) {
    checkPolygon(f.corners, soup.points.size(), name, f.line, "face " + std::to_string(f.index));
    soup.polygons.push_back(std::move(f.corners));
  }
  return soup;
}

}  // namespace

PolygonSoup parsePolygonSoup(std::string_view bytes, std::string_view extension, const std::string& name) {
  if (bytes.size() > kMaxMeshFileBytes) {
    fail(name, 0, "mesh file of " + std::to_string(bytes.size()) + " bytes is larger than the " +
                      std::to_string(kMaxMeshFileBytes >> 20) + " MiB cfplan reads");
  }
  PolygonSoup soup;
  if (extension == ".stl") soup = parseStl(bytes, name);
  else if (extension == ".obj") soup = parseObj(bytes, name);
  else if (extension == ".off") soup = parseOff(bytes, name);
  else if (extension == ".ply") soup = parsePly(bytes, name);
  else fail(name, 0, "unknown mesh format '" + std::string(extension) + "', expected .stl, .obj, .off or .ply");
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    if (!soup.points[i].allFinite()) fail(name, 0, "vertex " + std::to_string(i) + " is not a finite number");
  }
  return soup;
}

PolygonSoup readPolygonSoup(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": mesh file not found or not a file");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".stl" && ext != ".obj" && ext != ".off" && ext != ".ply") {
    throw InputError(path + ": unknown mesh format '" + ext + "', expected .stl, .obj, .off or .ply");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read mesh: " + ec.message());
  if (size > kMaxMeshFileBytes) {
    throw InputError(path + ": mesh file of " + std::to_string(size) + " bytes is larger than the " +
                     std::to_string(kMaxMeshFileBytes >> 20) + " MiB cfplan reads");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read mesh file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return parsePolygonSoup(bytes, ext, path);
}

// Here, not in mesh_io.cpp: the mission reader needs them without CGAL (the fuzz build).
Eigen::Vector3d TriangleMesh::boundsMin() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::boundsMax() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

}  // namespace cfplan::geometry
