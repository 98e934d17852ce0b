/// Our own PLY reader for the Replica layout: assimp drops custom face properties (object_id).
#include "io_internal.hpp"

#include <beyond/core/error.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

namespace beyond::io_detail {

namespace {

enum class PlyType { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };
enum class PlyFormat { kAscii, kBinaryLE, kBinaryBE };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kF32;
  bool is_list = false;
  PlyType count_type = PlyType::kU8;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
  /// Index of the property with this name, if any.
  std::optional<size_t> find(const char* n) const {
    for (size_t i = 0; i < props.size(); ++i)
      if (props[i].name == n) return i;
    return std::nullopt;
  }
};

std::optional<PlyType> parse_type(const std::string& s) {
  if (s == "char" || s == "int8") return PlyType::kI8;
  if (s == "uchar" || s == "uint8") return PlyType::kU8;
  if (s == "short" || s == "int16") return PlyType::kI16;
  if (s == "ushort" || s == "uint16") return PlyType::kU16;
  if (s == "int" || s == "int32") return PlyType::kI32;
  if (s == "uint" || s == "uint32") return PlyType::kU32;
  if (s == "float" || s == "float32") return PlyType::kF32;
  if (s == "double" || s == "float64") return PlyType::kF64;
  return std::nullopt;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::kI8:
    case PlyType::kU8:
      return 1;
    case PlyType::kI16:
    case PlyType::kU16:
      return 2;
    case PlyType::kI32:
    case PlyType::kU32:
    case PlyType::kF32:
      return 4;
    case PlyType::kF64:
      return 8;
  }
  return 4;
}

bool is_float(PlyType t) {
  return t == PlyType::kF32 || t == PlyType::kF64;
}

/// Largest value of an unsigned integer type, used to scale integer colours to [0, 1].
double colour_scale(PlyType t) {
  switch (t) {
    case PlyType::kU8:
      return 255.0;
    case PlyType::kU16:
      return 65535.0;
    case PlyType::kU32:
      return 4294967295.0;
    case PlyType::kI8:
      return 127.0;
    case PlyType::kI16:
      return 32767.0;
    case PlyType::kI32:
      return 2147483647.0;
    default:
      return 1.0;
  }
}

/// Reads scalar values from the body in the file's format.
class Reader {
 public:
  Reader(const std::string& data, size_t pos, PlyFormat fmt, std::string file)
      : d_(data), pos_(pos), fmt_(fmt), file_(std::move(file)) {}

  void set_context(std::string ctx) { ctx_ = std::move(ctx); }
  const std::string& file() const { return file_; }
  size_t remaining() const { return d_.size() - pos_; }

  double read(PlyType t) {
    if (fmt_ == PlyFormat::kAscii) return read_ascii(t);
    const size_t n = type_size(t);
    if (d_.size() - pos_ < n) truncated();
    unsigned char b[8];
    std::memcpy(b, d_.data() + pos_, n);
    pos_ += n;
    if (fmt_ == PlyFormat::kBinaryBE)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case PlyType::kI8:
        return static_cast<int8_t>(b[0]);
      case PlyType::kU8:
        return b[0];
      case PlyType::kI16:
        return load<int16_t>(b);
      case PlyType::kU16:
        return load<uint16_t>(b);
      case PlyType::kI32:
        return load<int32_t>(b);
      case PlyType::kU32:
        return load<uint32_t>(b);
      case PlyType::kF32:
        return load<float>(b);
      case PlyType::kF64:
        return load<double>(b);
    }
    return 0.0;
  }

  /// Reads an integer-typed value and checks it is one.
  int64_t read_int(PlyType t) {
    const double v = read(t);
    if (!std::isfinite(v) || v != std::floor(v)) fail("expected an integer");
    return static_cast<int64_t>(v);
  }

  [[noreturn]] void fail(const std::string& msg) const { throw InputError(file_, ctx_, msg); }
  [[noreturn]] void truncated() const { fail("file ends early (truncated)"); }

 private:
  template <class T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return static_cast<double>(v);
  }

  double read_ascii(PlyType t) {
    while (pos_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
    if (pos_ >= d_.size()) truncated();
    size_t end = pos_;
    while (end < d_.size() && !std::isspace(static_cast<unsigned char>(d_[end]))) ++end;
    const char* first = d_.data() + pos_;
    const char* last = d_.data() + end;
    if (first + 1 < last && *first == '+') ++first;  // from_chars takes no leading '+'
    double v = 0.0;
    std::from_chars_result res{};
    if (is_float(t)) {
      res = std::from_chars(first, last, v);
    } else {
      int64_t i = 0;
      res = std::from_chars(first, last, i);
      v = static_cast<double>(i);
    }
    if (res.ec != std::errc() || res.ptr != last)
      fail("bad number '" + std::string(first, last) + "'");
    pos_ = end;
    return v;
  }

  const std::string& d_;
  size_t pos_;
  PlyFormat fmt_;
  std::string file_;
  std::string ctx_;
};

/// Splits a header line into whitespace-separated words.
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

struct Header {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body = 0;  ///< byte offset of the first body byte
};

Header parse_header(const std::string& d, const std::string& file) {
  Header h;
  size_t pos = 0;
  bool have_format = false;
  int line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= d.size()) return false;
    size_t e = d.find('\n', pos);
    if (e == std::string::npos) e = d.size();
    line = d.substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = e < d.size() ? e + 1 : e;
    ++line_no;
    return true;
  };
  auto fail = [&](const std::string& msg) -> void {
    throw InputError(file, "header line " + std::to_string(line_no), msg);
  };
  std::string line;
  if (!next_line(line) || line != "ply")
    throw InputError(file, "", "not a PLY file (no 'ply' magic)");
  while (true) {
    if (!next_line(line)) throw InputError(file, "header", "file ends before end_header");
    const auto w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() < 2) fail("format line without a format");
      if (w[1] == "ascii")
        h.format = PlyFormat::kAscii;
      else if (w[1] == "binary_little_endian")
        h.format = PlyFormat::kBinaryLE;
      else if (w[1] == "binary_big_endian")
        h.format = PlyFormat::kBinaryBE;
      else
        fail("unknown format '" + w[1] + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) fail("expected 'element <name> <count>'");
      PlyElement el;
      el.name = w[1];
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), el.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size()) fail("bad element count");
      h.elements.push_back(std::move(el));
    } else if (w[0] == "property") {
      if (h.elements.empty()) fail("property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = parse_type(w[2]), it = parse_type(w[3]);
        if (!ct || !it || is_float(*ct)) fail("bad list types");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = w[4];
      } else if (w.size() == 3) {
        const auto t = parse_type(w[1]);
        if (!t) fail("unknown property type '" + w[1] + "'");
        p.type = *t;
        p.name = w[2];
      } else {
        fail("expected 'property <type> <name>' or 'property list <ct> <t> <name>'");
      }
      h.elements.back().props.push_back(std::move(p));
    } else {
      fail("unknown header keyword '" + w[0] + "'");
    }
  }
  if (!have_format) throw InputError(file, "header", "no format line");
  h.body = pos;
  return h;
}

void read_vertices(Reader& r, const PlyElement& el, Scene& s) {
  const auto px = el.find("x"), py = el.find("y"), pz = el.find("z");
  if (!px || !py || !pz) r.fail("vertex element lacks x, y or z");
  const auto nx = el.find("nx"), ny = el.find("ny"), nz = el.find("nz");
  const auto cr = el.find("red"), cg = el.find("green"), cb = el.find("blue");
  const bool has_n = nx && ny && nz, has_c = cr && cg && cb;
  for (const auto& p : el.props)
    if (p.is_list && (p.name == "x" || p.name == "y" || p.name == "z"))
      r.fail("vertex coordinate '" + p.name + "' is a list");
  // Every vertex takes at least one byte: a larger count means a truncated or corrupt file.
  if (el.count > r.remaining()) r.truncated();
  s.positions.resize(el.count);
  if (has_n) s.normals.resize(el.count);
  if (has_c) s.colors.resize(el.count);
  std::vector<double> vals(el.props.size());
  for (uint64_t v = 0; v < el.count; ++v) {
    for (size_t k = 0; k < el.props.size(); ++k) {
      const auto& p = el.props[k];
      if (p.is_list) {
        const int64_t n = r.read_int(p.count_type);
        for (int64_t i = 0; i < n; ++i) r.read(p.type);
      } else {
        vals[k] = r.read(p.type);
      }
    }
    const Vec3d pos(vals[*px], vals[*py], vals[*pz]);
    if (!pos.allFinite() || pos.cwiseAbs().maxCoeff() > std::numeric_limits<float>::max())
      throw InputError(r.file(), "vertex " + std::to_string(v), "coordinate is not a finite float");
    s.positions[v] = pos.cast<float>();
    if (has_n) {
      const Vec3f n(static_cast<float>(vals[*nx]), static_cast<float>(vals[*ny]),
                    static_cast<float>(vals[*nz]));
      s.normals[v] = n.allFinite() ? n : Vec3f::Zero();
    }
    if (has_c) {
      Vec3f c;
      const size_t idx[3] = {*cr, *cg, *cb};
      for (int k = 0; k < 3; ++k) {
        const auto& p = el.props[idx[k]];
        const double x = vals[idx[k]] / (is_float(p.type) ? 1.0 : colour_scale(p.type));
        c[k] = std::isfinite(x) ? static_cast<float>(std::clamp(x, 0.0, 1.0)) : 0.f;
      }
      s.colors[v] = c;
    }
  }
}

}  // namespace

PlyMesh read_ply(const fs::path& path) {
  const std::string file = path.string();
  const std::string d = read_file(path);
  const Header h = parse_header(d, file);
  Reader r(d, h.body, h.format, file);
  PlyMesh out;
  Scene& s = out.scene;
  bool have_vertices = false, have_faces = false;
  for (const PlyElement& el : h.elements) {
    r.set_context("element " + el.name);
    if (el.name == "vertex") {
      if (have_vertices) r.fail("a second vertex element");
      read_vertices(r, el, s);
      have_vertices = true;
    } else if (el.name == "face") {
      if (have_faces) r.fail("a second face element");
      if (!have_vertices) r.fail("face element before the vertex element");
      auto vi = el.find("vertex_indices");
      if (!vi) vi = el.find("vertex_index");
      if (!vi || !el.props[*vi].is_list) r.fail("face element lacks a vertex_indices list");
      const auto oi = el.find("object_id");
      if (oi && (el.props[*oi].is_list || is_float(el.props[*oi].type)))
        r.fail("face property object_id must be a scalar integer");
      out.has_object_id = oi.has_value();
      const auto nv = static_cast<int64_t>(s.positions.size());
      std::vector<int64_t> poly;
      for (uint64_t f = 0; f < el.count; ++f) {
        int64_t oid = 0;
        poly.clear();
        for (size_t k = 0; k < el.props.size(); ++k) {
          const auto& p = el.props[k];
          if (p.is_list) {
            const int64_t n = r.read_int(p.count_type);
            if (n < 0) r.fail("face " + std::to_string(f) + ": negative list length");
            for (int64_t i = 0; i < n; ++i) {
              const double x = r.read(p.type);
              if (k == *vi) {
                if (!std::isfinite(x) || x != std::floor(x) || x < 0 ||
                    x >= static_cast<double>(nv))
                  throw InputError(file, "face " + std::to_string(f),
                                   "vertex index out of range (the file has " + std::to_string(nv) +
                                       " vertices)");
                poly.push_back(static_cast<int64_t>(x));
              }
            }
          } else if (oi && k == *oi) {
            oid = r.read_int(p.type);
            if (oid < std::numeric_limits<int32_t>::min() ||
                oid > std::numeric_limits<int32_t>::max())
              throw InputError(file, "face " + std::to_string(f) + ".object_id", "out of range");
          } else {
            r.read(p.type);
          }
        }
        for (size_t i = 1; i + 1 < poly.size(); ++i) {  // fan: (0, i, i+1)
          s.triangles.emplace_back(static_cast<int>(poly[0]), static_cast<int>(poly[i]),
                                   static_cast<int>(poly[i + 1]));
          out.face_object.push_back(static_cast<int32_t>(oid));
        }
      }
      have_faces = true;
    } else if (!el.props.empty()) {  // an element with no properties has no data to skip
      for (uint64_t i = 0; i < el.count; ++i)
        for (const auto& p : el.props) {
          if (p.is_list) {
            const int64_t n = r.read_int(p.count_type);
            for (int64_t j = 0; j < n; ++j) r.read(p.type);
          } else {
            r.read(p.type);
          }
        }
    }
  }
  if (!have_vertices) throw InputError(file, "", "no vertex element");
  if (!have_faces) throw InputError(file, "", "no face element");
  s.triangle_object.assign(s.triangles.size(), 0);
  return out;
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "encode_zup_ply writes host-order values into a binary_little_endian PLY");

Vec3f to_zup(const Vec3f& p) {
  return Vec3f(p.x(), -p.z(), p.y());
}

void zup_to_yup(Scene& scene) {
  for (auto& p : scene.positions) p = Vec3f(p.x(), p.z(), -p.y());
  for (auto& n : scene.normals) n = Vec3f(n.x(), n.z(), -n.y());
}

void check_scene_id(const Scene& scene, const char* forbidden) {
  if (scene.id.empty() || scene.id.find_first_of(forbidden) != std::string::npos ||
      scene.id == "." || scene.id == "..")
    throw Error("cannot save scene: invalid scene id '" + scene.id + "'");
}

std::string encode_zup_ply(const Scene& scene, const std::vector<int32_t>& face_object) {
  if (face_object.size() != scene.triangles.size())
    throw Error("encode_zup_ply: " + std::to_string(face_object.size()) + " face ids for " +
                std::to_string(scene.triangles.size()) + " triangles");
  auto put = [](std::string& out, const auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    out.append(b, sizeof v);
  };
  const bool colours = scene.colors.size() == scene.positions.size();
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(scene.positions.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "element face " +
                    std::to_string(scene.triangles.size()) +
                    "\nproperty list uchar int vertex_indices\nproperty int object_id\n"
                    "end_header\n";
  for (size_t v = 0; v < scene.positions.size(); ++v) {
    const Vec3f p = to_zup(scene.positions[v]);
    for (int k = 0; k < 3; ++k) put(ply, p[k]);
    const Vec3f c = colours ? scene.colors[v] : Vec3f(0.7f, 0.7f, 0.7f);
    for (int k = 0; k < 3; ++k)
      ply.push_back(static_cast<char>(std::lround(std::clamp(c[k], 0.f, 1.f) * 255.f)));
  }
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    ply.push_back(3);
    for (int k = 0; k < 3; ++k) put(ply, static_cast<int32_t>(scene.triangles[t][k]));
    put(ply, face_object[t]);
  }
  return ply;
}

}  // namespace beyond::io_detail
