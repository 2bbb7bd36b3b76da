// scene/src/mitsuba.cc — the Mitsuba scene XML reader (mitsuba.h), on pugixml.
#include "nusselt/scene/mitsuba.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <pugixml.hpp>

#include "nusselt/robust/error.h"
#include "nusselt/scene/validate.h"
#include "readers.h"

namespace nusselt::scene {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// A 4x4 affine transform, row-major: p' = M p for column vectors (Mitsuba's convention).
struct Matrix {
  std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double& at(int r, int c) { return m[static_cast<std::size_t>(4 * r + c)]; }
  double at(int r, int c) const { return m[static_cast<std::size_t>(4 * r + c)]; }
  Vec3 Point(const Vec3& p) const {
    Vec3 q;
    for (int r = 0; r < 3; ++r) q[r] = at(r, 0) * p.x + at(r, 1) * p.y + at(r, 2) * p.z + at(r, 3);
    return q;
  }
  Vec3 Direction(const Vec3& d) const {
    Vec3 q;
    for (int r = 0; r < 3; ++r) q[r] = at(r, 0) * d.x + at(r, 1) * d.y + at(r, 2) * d.z;
    return q;
  }
  double LinearDeterminant() const {
    return at(0, 0) * (at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1)) -
           at(0, 1) * (at(1, 0) * at(2, 2) - at(1, 2) * at(2, 0)) +
           at(0, 2) * (at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0));
  }
};

// a * b (apply b first).
Matrix operator*(const Matrix& a, const Matrix& b) {
  Matrix c;
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 4; ++k) {
      double s = 0.0;
      for (int j = 0; j < 4; ++j) s += a.at(r, j) * b.at(j, k);
      c.at(r, k) = s;
    }
  }
  return c;
}

Vec3 Cross(const Vec3& a, const Vec3& b) {
  return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
double Length(const Vec3& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

bool Finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
std::string Rgb(const Vec3& v) { return Num(v.x) + " " + Num(v.y) + " " + Num(v.z); }

bool Is(const pugi::xml_node& n, const char* name) { return std::string_view(n.name()) == name; }

// Material under construction for a BSDF element: its reflectance and sidedness.
struct Surface {
  Vec3 reflectance{0.5};
  bool two_sided = false;
};

class Reader {
 public:
  Reader(std::string path, const LoadOptions& options)
      : path_(std::move(path)), options_(options) {}

  Scene Run() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw Error(ErrorCode::kBadFile, path_ + ": cannot open the scene file");
    text_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text_.size(); ++i) {
      if (text_[i] == '\n') line_starts_.push_back(i + 1);
    }
    const pugi::xml_parse_result parsed =
        doc_.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed) {
      throw Error(ErrorCode::kBadFile, path_ + ":" + std::to_string(LineAt(parsed.offset)) +
                                           ": malformed XML: " + parsed.description());
    }
    const pugi::xml_node root = doc_.document_element();
    if (!Is(root, "scene")) {
      Fail(root, "the root element is <" + std::string(root.name()) + ">, not <scene>");
    }
    scene_.source = path_;
    // Definitions first, so references may come before what they name.
    for (const pugi::xml_node& n : root.children()) {
      if (n.type() != pugi::node_element) continue;
      if (Is(n, "default")) {
        defaults_["$" + Attr(n, "name")] = Attr(n, "value");
      } else if (Is(n, "bsdf") || Is(n, "texture")) {
        const pugi::xml_attribute id = n.attribute("id");
        if (!id) {
          if (Is(n, "bsdf")) Fail(n, "a top-level <bsdf> needs an id (what refers to it?)");
          continue;
        }
        if (!ids_.emplace(id.value(), n).second) {
          Fail(n, "the id '" + std::string(id.value()) + "' is defined twice");
        }
      }
    }
    for (const pugi::xml_node& n : root.children()) {
      if (n.type() != pugi::node_element) continue;
      const std::string_view name = n.name();
      if (name == "shape") {
        ReadShape(n);
      } else if (name == "sensor") {
        ReadSensor(n);
      } else if (name == "emitter") {
        Warn(n, "emitter '" + Type(n) + "' is not an area emitter of a shape: ignored");
      } else if (name == "bsdf" || name == "default") {
        // read above / when referenced
      } else if (name == "texture") {
        // checked below, once every shape has been read
      } else if (name == "integrator" || name == "sampler" || name == "film" || name == "rfilter" ||
                 name == "mode") {
        // Render settings: nothing a diffuse scene needs.
      } else if (name == "medium" || name == "phase") {
        Warn(n, "<" + std::string(name) + "> (participating media) is not supported: ignored");
      } else if (name == "hide") {
        Warn(n, "<hide> ignored");
      } else if (name == "include") {
        Fail(n, "<include> is not supported (merge the included file into this one)");
      } else {
        Fail(n, "unknown element <" + std::string(name) + "> in <scene>");
      }
    }
    for (const auto& [id, n] : ids_) {
      if (Is(n, "texture") && !used_textures_.count(id)) {
        Warn(n, "texture '" + id + "' is not used as a reflectance: ignored");
      }
    }
    for (std::size_t k = 0; k < scene_.faces.size(); ++k) {
      ValidateFace(scene_.faces[k], k, options_, scene_.warnings);
    }
    return std::move(scene_);
  }

 private:
  // ---- positions, messages ----
  int LineAt(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(),
                                     static_cast<std::size_t>(offset));
    return static_cast<int>(it - line_starts_.begin());
  }
  int Line(const pugi::xml_node& n) const { return LineAt(n.offset_debug()); }
  std::string Where(const pugi::xml_node& n) const { return path_ + ":" + std::to_string(Line(n)); }
  [[noreturn]] void Fail(const pugi::xml_node& n, const std::string& why) const {
    throw Error(ErrorCode::kBadFile, Where(n) + ": " + why);
  }
  void Warn(const pugi::xml_node& n, const std::string& what) {
    scene_.warnings.push_back(Where(n) + ": " + what);
  }

  // ---- attributes and numbers ----
  // The attribute's value with $name defaults substituted; error when it is missing.
  std::string Attr(const pugi::xml_node& n, const char* name) const {
    const pugi::xml_attribute a = n.attribute(name);
    if (!a) {
      Fail(n, "<" + std::string(n.name()) + "> lacks the attribute '" + name + "'");
    }
    return Substitute(n, a.value());
  }
  std::string Substitute(const pugi::xml_node& n, std::string v) const {
    for (std::size_t at = v.find('$'); at != std::string::npos; at = v.find('$', at)) {
      std::size_t end = at + 1;
      while (end < v.size() &&
             (std::isalnum(static_cast<unsigned char>(v[end])) || v[end] == '_')) {
        ++end;
      }
      const auto it = defaults_.find(v.substr(at, end - at));
      if (it == defaults_.end()) {
        Fail(n, "'" + v.substr(at, end - at) + "' is not defined by a <default>");
      }
      v.replace(at, end - at, it->second);
      at += it->second.size();
    }
    return v;
  }
  std::string Type(const pugi::xml_node& n) const { return Attr(n, "type"); }
  std::string NameOf(const pugi::xml_node& n) const {
    return n.attribute("name") ? Substitute(n, n.attribute("name").value()) : std::string();
  }

  // Numbers separated by commas and/or white space; each finite.
  std::vector<double> Numbers(const pugi::xml_node& n, const std::string& text,
                              const char* what) const {
    std::vector<double> out;
    std::size_t i = 0;
    while (true) {
      while (i < text.size() &&
             (text[i] == ',' || std::isspace(static_cast<unsigned char>(text[i])))) {
        ++i;
      }
      if (i == text.size()) break;
      std::size_t j = i;
      while (j < text.size() && text[j] != ',' &&
             !std::isspace(static_cast<unsigned char>(text[j]))) {
        ++j;
      }
      std::string_view tok(text.data() + i, j - i);
      if (tok.size() > 1 && tok[0] == '+') tok.remove_prefix(1);
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
      if (ec == std::errc::result_out_of_range) {
        Fail(n, std::string(what) + ": '" + std::string(tok) + "' is out of the range of a double");
      }
      if (ec != std::errc() || ptr != tok.data() + tok.size()) {
        Fail(n, std::string(what) + ": '" + std::string(tok) + "' is not a number");
      }
      if (!std::isfinite(v)) {
        Fail(n, std::string(what) + ": '" + std::string(tok) + "' is not finite (NaN or infinite)");
      }
      out.push_back(v);
      i = j;
    }
    return out;
  }
  double Number(const pugi::xml_node& n, const char* attr) const {
    const std::vector<double> v = Numbers(n, Attr(n, attr), attr);
    if (v.size() != 1) Fail(n, std::string("'") + attr + "' must be one number");
    return v[0];
  }
  Vec3 Triple(const pugi::xml_node& n, const char* attr) const {
    const std::vector<double> v = Numbers(n, Attr(n, attr), attr);
    if (v.size() != 3) Fail(n, std::string("'") + attr + "' must be three numbers");
    return Vec3(v[0], v[1], v[2]);
  }
  // An x/y/z triple given as attributes x, y, z (each defaulting to `fallback`) or as `value`.
  Vec3 XyzOrValue(const pugi::xml_node& n, double fallback) const {
    if (n.attribute("value")) {
      const std::vector<double> v = Numbers(n, Attr(n, "value"), "value");
      if (v.size() == 1) return Vec3(v[0]);
      if (v.size() == 3) return Vec3(v[0], v[1], v[2]);
      Fail(n, "'value' must be one or three numbers");
    }
    Vec3 out(fallback);
    const char* names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      if (n.attribute(names[k])) out[k] = Number(n, names[k]);
    }
    return out;
  }

  // The child property element called `name` (any of `spellings`), or an empty node.
  static pugi::xml_node Property(const pugi::xml_node& n,
                                 std::initializer_list<const char*> spellings) {
    for (const pugi::xml_node& c : n.children()) {
      if (c.type() != pugi::node_element) continue;
      for (const char* s : spellings) {
        if (std::string_view(c.attribute("name").value()) == s) return c;
      }
    }
    return {};
  }

  // ---- transforms ----
  Matrix ReadTransform(const pugi::xml_node& t) const {
    Matrix total;
    for (const pugi::xml_node& op : t.children()) {
      if (op.type() != pugi::node_element) continue;
      Matrix m;
      if (Is(op, "translate")) {
        const Vec3 d = XyzOrValue(op, 0.0);
        m.at(0, 3) = d.x, m.at(1, 3) = d.y, m.at(2, 3) = d.z;
      } else if (Is(op, "scale")) {
        const Vec3 s = XyzOrValue(op, 1.0);
        m.at(0, 0) = s.x, m.at(1, 1) = s.y, m.at(2, 2) = s.z;
      } else if (Is(op, "rotate")) {
        Vec3 a = XyzOrValue(op, 0.0);
        const double l = Length(a);
        if (!(l > 0.0)) Fail(op, "<rotate> needs a non-zero axis");
        a /= l;
        const double angle = Number(op, "angle") * kPi / 180.0;
        const double c = std::cos(angle), s = std::sin(angle), t1 = 1.0 - c;
        // Rodrigues: R = c I + s [a]x + (1 - c) a a^T (right-handed about a).
        m.at(0, 0) = c + t1 * a.x * a.x;
        m.at(0, 1) = t1 * a.x * a.y - s * a.z;
        m.at(0, 2) = t1 * a.x * a.z + s * a.y;
        m.at(1, 0) = t1 * a.y * a.x + s * a.z;
        m.at(1, 1) = c + t1 * a.y * a.y;
        m.at(1, 2) = t1 * a.y * a.z - s * a.x;
        m.at(2, 0) = t1 * a.z * a.x - s * a.y;
        m.at(2, 1) = t1 * a.z * a.y + s * a.x;
        m.at(2, 2) = c + t1 * a.z * a.z;
      } else if (Is(op, "matrix")) {
        const std::vector<double> v = Numbers(op, Attr(op, "value"), "matrix");
        if (v.size() == 16) {
          for (std::size_t i = 0; i < 16; ++i) m.m[i] = v[i];
          if (m.at(3, 0) != 0.0 || m.at(3, 1) != 0.0 || m.at(3, 2) != 0.0 || m.at(3, 3) != 1.0) {
            Fail(op,
                 "the matrix's last row must be 0 0 0 1 (a projective transform is not "
                 "supported)");
          }
        } else if (v.size() == 9) {
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) m.at(r, c) = v[static_cast<std::size_t>(3 * r + c)];
          }
        } else {
          Fail(op, "a matrix has 16 (or 9) values, not " + std::to_string(v.size()));
        }
      } else if (Is(op, "lookat")) {
        const Vec3 o = Triple(op, "origin"), target = Triple(op, "target");
        Vec3 up = op.attribute("up") ? Triple(op, "up") : Vec3(0, 1, 0);
        Vec3 dir = target - o;
        if (!(Length(dir) > 0.0)) Fail(op, "<lookat> origin and target coincide");
        dir /= Length(dir);
        Vec3 left = Cross(up, dir);
        if (!op.attribute("up") && !(Length(left) > 0.0)) {
          up = Vec3(0, 0, 1);
          left = Cross(up, dir);
        }
        if (!(Length(left) > 0.0)) Fail(op, "<lookat> up is parallel to the view direction");
        left /= Length(left);
        const Vec3 new_up = Cross(dir, left);
        for (int r = 0; r < 3; ++r) {
          m.at(r, 0) = left[r], m.at(r, 1) = new_up[r], m.at(r, 2) = dir[r], m.at(r, 3) = o[r];
        }
      } else {
        Fail(op, "unknown transform <" + std::string(op.name()) + ">");
      }
      for (double x : m.m) {
        if (!std::isfinite(x)) Fail(op, "the transform is not finite");
      }
      total = m * total;
    }
    for (double x : total.m) {
      if (!std::isfinite(x)) Fail(t, "the transform is not finite (it overflows)");
    }
    return total;
  }
  Matrix ToWorld(const pugi::xml_node& n) const {
    Matrix m;
    bool seen = false;
    for (const pugi::xml_node& c : n.children("transform")) {
      const std::string name = NameOf(c);
      if (name != "toWorld" && name != "to_world") {
        Fail(c, "unknown transform '" + name + "' (expected toWorld or to_world)");
      }
      if (seen) Fail(c, "a second " + name + " transform");
      seen = true;
      m = ReadTransform(c);
    }
    return m;
  }

  // ---- colours ----
  // An rgb / srgb / spectrum / float property as linear RGB.
  Vec3 Colour(const pugi::xml_node& p) {
    const std::string what = "'" + NameOf(p) + "'";
    if (Is(p, "rgb") || Is(p, "float")) {
      const std::vector<double> v = Numbers(p, Attr(p, "value"), what.c_str());
      if (v.size() == 1) return Vec3(v[0]);
      if (v.size() == 3 && Is(p, "rgb")) return Vec3(v[0], v[1], v[2]);
      Fail(p, what + " must be " + (Is(p, "rgb") ? "one or three numbers" : "one number"));
    }
    if (Is(p, "srgb")) {
      const std::string value = Attr(p, "value");
      Vec3 c;
      if (!value.empty() && value[0] == '#') {
        if (value.size() != 7 ||
            value.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos) {
          Fail(p, what + ": '" + value + "' is not #RRGGBB");
        }
        for (int k = 0; k < 3; ++k) {
          c[k] =
              std::stoi(value.substr(static_cast<std::size_t>(1 + 2 * k), 2), nullptr, 16) / 255.0;
        }
      } else {
        const std::vector<double> v = Numbers(p, value, what.c_str());
        if (v.size() != 1 && v.size() != 3) Fail(p, what + " must be one or three numbers");
        c = v.size() == 1 ? Vec3(v[0]) : Vec3(v[0], v[1], v[2]);
      }
      // sRGB transfer function to linear.
      for (int k = 0; k < 3; ++k) {
        const double s = c[k];
        c[k] = s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
      }
      return c;
    }
    if (Is(p, "spectrum")) {
      const std::string value = Attr(p, "value");
      if (value.find(':') == std::string::npos) {
        const std::vector<double> v = Numbers(p, value, what.c_str());
        if (v.size() != 1) Fail(p, what + ": a spectrum is one value or wavelength:value pairs");
        return Vec3(v[0]);
      }
      std::string values;
      std::size_t count = 0;
      double sum = 0.0;
      std::istringstream pairs(value);
      for (std::string item; std::getline(pairs, item, ',');) {
        const std::size_t colon = item.find(':');
        if (colon == std::string::npos) Fail(p, what + ": '" + item + "' is not wavelength:value");
        (void)Numbers(p, item.substr(0, colon), what.c_str());
        const std::vector<double> v = Numbers(p, item.substr(colon + 1), what.c_str());
        if (v.size() != 1) Fail(p, what + ": '" + item + "' is not wavelength:value");
        sum += v[0];
        ++count;
      }
      if (count == 0) Fail(p, what + ": an empty spectrum");
      const double mean = sum / static_cast<double>(count);
      Warn(p,
           what + ": a sampled spectrum is approximated by the mean of its values, " + Num(mean));
      return Vec3(mean);
    }
    Fail(p, what + ": <" + std::string(p.name()) + "> is not a colour (rgb, srgb, spectrum)");
  }
  Vec3 Reflectance(const pugi::xml_node& p) {
    if (Is(p, "texture") || Is(p, "ref")) {
      if (Is(p, "ref")) used_textures_.insert(Attr(p, "id"));
      Warn(p, "textured reflectance is not supported: 0.5 is used");
      return Vec3(0.5);
    }
    const Vec3 c = Colour(p);
    for (int k = 0; k < 3; ++k) {
      if (c[k] < 0.0 || c[k] > 1.0) {
        Fail(p, "the reflectance " + Rgb(c) + " is outside [0, 1] (a diffuse reflectance)");
      }
    }
    return c;
  }

  // ---- BSDFs ----
  // The surface of a BSDF element (after following refs); `depth` bounds reference cycles.
  Surface ReadBsdf(const pugi::xml_node& b, int depth = 0) {
    if (depth > 16) Fail(b, "BSDF references nest too deep (a cycle?)");
    if (Is(b, "ref")) {
      const std::string id = Attr(b, "id");
      const auto it = ids_.find(id);
      if (it == ids_.end() || !Is(it->second, "bsdf")) {
        Fail(b, "<ref id=\"" + id + "\"> names no BSDF");
      }
      return ReadBsdf(it->second, depth + 1);
    }
    const std::string type = Type(b);
    for (const pugi::xml_node& c : b.children()) {
      if (c.type() != pugi::node_element) continue;
      static const std::set<std::string_view> kProperties = {
          "string",  "boolean", "integer", "float", "rgb",   "srgb",   "spectrum",
          "texture", "ref",     "bsdf",    "hide",  "point", "vector", "transform"};
      if (!kProperties.count(c.name())) {
        Fail(c, "unknown element <" + std::string(c.name()) + "> in <bsdf>");
      }
      if (Is(c, "hide")) Warn(c, "<hide> ignored");
    }
    // The first nested BSDF (element or reference to one).
    pugi::xml_node inner;
    for (const pugi::xml_node& c : b.children()) {
      if (Is(c, "bsdf") || (Is(c, "ref") && ids_.count(c.attribute("id").value()) &&
                            Is(ids_.at(c.attribute("id").value()), "bsdf"))) {
        inner = c;
        break;
      }
    }
    if (type == "diffuse") {
      Surface s;
      if (const pugi::xml_node r = Property(b, {"reflectance"})) s.reflectance = Reflectance(r);
      return s;
    }
    if (type == "twosided") {
      if (!inner) Fail(b, "a twosided BSDF needs a BSDF inside");
      Surface s = ReadBsdf(inner, depth + 1);
      s.two_sided = true;
      return s;
    }
    // Not diffuse: the documented fallback (mitsuba.h).
    const std::string id =
        b.attribute("id") ? " (id '" + std::string(b.attribute("id").value()) + "')" : "";
    if (inner && !Property(b, {"diffuseReflectance", "diffuse_reflectance", "reflectance",
                               "base_color", "baseColor"})) {
      Warn(b, "bsdf '" + type + "'" + id + " is not diffuse: the BSDF inside it is used");
      return ReadBsdf(inner, depth + 1);
    }
    Surface s;
    if (const pugi::xml_node r = Property(b, {"diffuseReflectance", "diffuse_reflectance"})) {
      s.reflectance = Reflectance(r);
    } else if (const pugi::xml_node r2 = Property(b, {"reflectance"})) {
      s.reflectance = Reflectance(r2);
    } else if (const pugi::xml_node r3 = Property(b, {"base_color", "baseColor"})) {
      s.reflectance = Reflectance(r3);
    }
    Warn(b, "bsdf '" + type + "'" + id +
                " is not diffuse: treated as an opaque diffuse surface of reflectance " +
                Rgb(s.reflectance) + " (mitsuba.h)");
    return s;
  }
  // The material index of a BSDF element, made once per element.
  int MaterialOf(const pugi::xml_node& b) {
    pugi::xml_node target = b;
    if (Is(b, "ref")) {
      const std::string id = Attr(b, "id");
      const auto it = ids_.find(id);
      if (it == ids_.end() || !Is(it->second, "bsdf")) {
        Fail(b, "<ref id=\"" + id + "\"> names no BSDF");
      }
      target = it->second;
    }
    const auto known = material_of_.find(target.offset_debug());
    if (known != material_of_.end()) return known->second;
    const Surface s = ReadBsdf(target);
    Material m;
    m.name = target.attribute("id") ? std::string(target.attribute("id").value())
                                    : "bsdf_" + std::to_string(Line(target));
    m.reflectance = s.reflectance;
    m.two_sided = s.two_sided;
    m.where = SourceLocation{path_, Line(target)};
    scene_.materials.push_back(m);
    const int index = static_cast<int>(scene_.materials.size()) - 1;
    material_of_[target.offset_debug()] = index;
    return index;
  }
  int DefaultMaterial() {
    if (default_material_ < 0) {
      scene_.materials.push_back(
          Material{"default_diffuse", Vec3(0.5), Vec3(0.0), false, SourceLocation{path_, 0}});
      default_material_ = static_cast<int>(scene_.materials.size()) - 1;
    }
    return default_material_;
  }

  // ---- shapes ----
  void ReadShape(const pugi::xml_node& s) {
    const std::string type = Type(s);
    pugi::xml_node bsdf, emitter;
    bool flip = false;
    for (const pugi::xml_node& c : s.children()) {
      if (c.type() != pugi::node_element) continue;
      const std::string_view name = c.name();
      if (name == "bsdf" || name == "ref") {
        if (bsdf) Fail(c, "a shape has one BSDF (a second one here)");
        bsdf = c;
      } else if (name == "emitter") {
        if (emitter) Fail(c, "a shape has one emitter (a second one here)");
        emitter = c;
      } else if (name == "boolean") {
        const std::string n = NameOf(c);
        if (n == "flipNormals" || n == "flip_normals") {
          const std::string v = Attr(c, "value");
          if (v != "true" && v != "false") Fail(c, "a boolean is true or false, not '" + v + "'");
          flip = v == "true";
        }
      } else if (name == "hide") {
        Warn(c, "<hide> ignored");
      } else if (name == "medium") {
        Warn(c, "<medium> is not supported: ignored");
      } else if (name != "string" && name != "integer" && name != "float" && name != "transform" &&
                 name != "point" && name != "vector" && name != "rgb" && name != "spectrum") {
        Fail(c, "unknown element <" + std::string(name) + "> in <shape>");
      }
    }
    const Matrix m = ToWorld(s);
    const double det = m.LinearDeterminant();
    if (!(det != 0.0) || !std::isfinite(det)) Fail(s, "the shape's transform is singular");

    std::vector<Face> faces;
    if (type == "obj") {
      const pugi::xml_node file = Property(s, {"filename"});
      if (!file || !Is(file, "string")) Fail(s, "an obj shape needs <string name=\"filename\">");
      const fs::path rel = Attr(file, "value");
      const std::string obj =
          (rel.is_absolute() ? rel : fs::path(path_).parent_path() / rel).string();
      std::error_code folder_ec;
      if (fs::is_directory(obj, folder_ec)) {
        Fail(file, "the OBJ file of this shape: " + obj + ": is a folder, not an OBJ file");
      }
      LoadOptions o = options_;
      o.allow_missing_materials = true;  // the shape's BSDF replaces the OBJ's materials
      o.emitters.clear();
      Scene mesh;
      try {
        mesh = internal::ReadObj(obj, o);
      } catch (const Error& e) {
        Fail(file, std::string("the OBJ file of this shape: ") + e.what());
      }
      for (std::string& w : mesh.warnings) {
        if (w.find("material") == std::string::npos && w.find("mtllib") == std::string::npos) {
          scene_.warnings.push_back(std::move(w));
        }
      }
      for (Face& f : mesh.faces) {
        for (Vec3& v : f.vertices) v = m.Point(v);
        if (flip) std::reverse(f.vertices.begin(), f.vertices.end());
        faces.push_back(std::move(f));
      }
    } else if (type == "rectangle" || type == "cube") {
      std::vector<std::vector<Vec3>> polys;
      if (type == "rectangle") {
        polys.push_back({Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)});
      } else {
        for (int axis = 0; axis < 3; ++axis) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (const double side : {-1.0, 1.0}) {
            std::vector<Vec3> q;
            constexpr double kCorners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (const auto& corner : kCorners) {
              Vec3 p;
              p[axis] = side, p[u] = corner[0], p[v] = corner[1];
              q.push_back(p);
            }
            if (side < 0) std::reverse(q.begin(), q.end());  // e_u x e_v = +e_axis
            polys.push_back(std::move(q));
          }
        }
      }
      for (std::vector<Vec3>& q : polys) {
        Face f;
        for (const Vec3& v : q) f.vertices.push_back(m.Point(v));
        // A mirroring transform turns the winding; Mitsuba's normal (inverse transpose) does not.
        if ((det < 0.0) != flip) std::reverse(f.vertices.begin(), f.vertices.end());
        f.where = SourceLocation{path_, Line(s)};
        faces.push_back(std::move(f));
      }
    } else {
      Fail(s, "unsupported shape type '" + type + "' (supported: obj, rectangle, cube)");
    }

    int material = bsdf ? MaterialOf(bsdf) : DefaultMaterial();
    if (emitter) {
      const std::string etype = Type(emitter);
      if (etype != "area") Fail(emitter, "a shape's emitter must be 'area', not '" + etype + "'");
      Vec3 radiance(1.0);  // Mitsuba's default
      for (const pugi::xml_node& c : emitter.children()) {
        if (c.type() != pugi::node_element) continue;
        if (Is(c, "hide")) {
          Warn(c, "<hide> ignored");
        } else if (NameOf(c) == "radiance") {
          radiance = Colour(c);
        } else if (!Is(c, "float") && !Is(c, "string") && !Is(c, "integer") && !Is(c, "boolean") &&
                   !Is(c, "rgb") && !Is(c, "spectrum")) {
          Fail(c, "unknown element <" + std::string(c.name()) + "> in <emitter>");
        }
      }
      for (int k = 0; k < 3; ++k) {
        if (radiance[k] < 0.0) Fail(emitter, "a negative radiance " + Rgb(radiance));
      }
      Material e = scene_.materials[static_cast<std::size_t>(material)];
      e.name = "emitter_" + std::to_string(Line(emitter));
      e.emission = radiance * kPi;  // a Lambertian emitter's radiosity E = pi L
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(e.emission[k])) Fail(emitter, "the radiance overflows");
      }
      e.where = SourceLocation{path_, Line(emitter)};
      scene_.materials.push_back(e);
      material = static_cast<int>(scene_.materials.size()) - 1;
    }
    for (Face& f : faces) {
      f.material = material;
      scene_.faces.push_back(std::move(f));
    }
  }

  // ---- the sensor ----
  void ReadSensor(const pugi::xml_node& s) {
    const std::string type = Type(s);
    if (type == "thinlens") {
      Warn(s, "a thinlens sensor is read as a perspective one (no depth of field)");
    } else if (type != "perspective") {
      Warn(s, "sensor '" + type + "' is not a perspective camera: the scene has no camera");
      return;
    }
    if (scene_.camera) {
      Warn(s, "a second sensor: the first one is the scene's camera");
      return;
    }
    int width = 768, height = 576;
    for (const pugi::xml_node& film : s.children("film")) {
      if (const pugi::xml_node w = Property(film, {"width"})) width = Integer(w);
      if (const pugi::xml_node h = Property(film, {"height"})) height = Integer(h);
    }
    const Matrix m = ToWorld(s);
    Camera c;
    c.eye = m.Point(Vec3(0, 0, 0));
    c.look_at = m.Point(Vec3(0, 0, 1));
    c.up = m.Direction(Vec3(0, 1, 0));
    if (!Finite(c.eye) || !Finite(c.look_at) || !Finite(c.up) || c.eye == c.look_at ||
        !(Length(Cross(c.look_at - c.eye, c.up)) > 0.0)) {
      Fail(s, "the sensor's transform gives no view direction and up vector");
    }
    // Mitsuba's camera frame (left, up, dir) has determinant +1 (lookat: left = up x dir): the
    // image's right is dir x up, as for Camera. A negative determinant mirrors the image.
    if (!(m.LinearDeterminant() > 0.0)) {
      Warn(s, "the sensor's transform mirrors: the image would be mirrored left to right");
    }
    double fov = 0.0;
    std::string axis = "x";
    if (const pugi::xml_node f = Property(s, {"fov"})) {
      fov = Number(f, "value");
      if (!(fov > 0.0 && fov < 180.0)) Fail(f, "fov must be in (0, 180) degrees");
    } else {
      double mm = 50.0;
      if (const pugi::xml_node fl = Property(s, {"focalLength", "focal_length"})) {
        std::string v = Attr(fl, "value");
        if (v.size() > 2 && v.substr(v.size() - 2) == "mm") v.resize(v.size() - 2);
        const std::vector<double> n = Numbers(fl, v, "focal length");
        if (n.size() != 1 || !(n[0] > 0.0)) Fail(fl, "the focal length must be a positive number");
        mm = n[0];
      }
      fov = 2.0 * std::atan(18.0 / mm) * 180.0 / kPi;  // 36 mm film width
    }
    if (const pugi::xml_node a = Property(s, {"fovAxis", "fov_axis"})) axis = Attr(a, "value");
    const double w = width, h = height, t = std::tan(fov * kPi / 360.0);
    double tv = 0.0;  // tan(vertical fov / 2)
    if (axis == "x") {
      tv = t * h / w;
    } else if (axis == "y") {
      tv = t;
    } else if (axis == "diagonal") {
      tv = t * h / std::sqrt(w * w + h * h);
    } else if (axis == "smaller") {
      tv = w < h ? t * h / w : t;
    } else if (axis == "larger") {
      tv = w > h ? t * h / w : t;
    } else {
      Fail(Property(s, {"fovAxis", "fov_axis"}),
           "unknown fovAxis '" + axis + "' (x, y, diagonal, smaller, larger)");
    }
    c.vertical_fov_degrees = 2.0 * std::atan(tv) * 180.0 / kPi;
    // A tiny fov or an extreme film aspect can round the vertical angle to 0 or 180.
    if (!(c.vertical_fov_degrees > 0.0 && c.vertical_fov_degrees < 180.0)) {
      Fail(s, "the sensor's fov and film size give a vertical field of view of " +
                  Num(c.vertical_fov_degrees) + " degrees, outside (0, 180)");
    }
    c.width = width;
    c.height = height;
    scene_.camera = c;
  }
  int Integer(const pugi::xml_node& n) const {
    const std::string v = Attr(n, "value");
    int out = 0;
    const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || ptr != v.data() + v.size() || out <= 0 || out > (1 << 16)) {
      Fail(n, "'" + v + "' is not an image size (a positive integer up to 65536)");
    }
    return out;
  }

  std::string path_;
  LoadOptions options_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
  pugi::xml_document doc_;
  Scene scene_;
  std::map<std::string, std::string> defaults_;
  std::map<std::string, pugi::xml_node> ids_;
  std::set<std::string> used_textures_;
  std::map<std::ptrdiff_t, int> material_of_;
  int default_material_ = -1;
};

}  // namespace

namespace internal {

Scene ReadMitsuba(const std::string& path, const LoadOptions& options) {
  return Reader(path, options).Run();
}

}  // namespace internal

Scene LoadMitsuba(const std::string& path, const LoadOptions& options) {
  internal::CheckLoadOptions(options);
  Scene scene = internal::ReadMitsuba(path, options);
  internal::WarnIfNoFaces(scene);
  ApplyMaterialOptions(scene, options);
  return scene;
}

}  // namespace nusselt::scene
