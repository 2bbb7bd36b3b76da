// scene/src/obj_loader.cc — LoadObj (obj.h): tinyobjloader for the structure, a validation pass
// over the same bytes for line-accurate errors and correctly rounded coordinates.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>

#include "nusselt/robust/error.h"
#include "nusselt/scene/obj.h"
#include "nusselt/scene/validate.h"
#include "readers.h"

namespace nusselt::scene {
namespace {

namespace fs = std::filesystem;

// tinyobjloader stores a face's vertex count in an unsigned char.
constexpr std::size_t kMaxFaceVertices = 255;

// Whitespace-separated tokens (space and tab, as tinyobjloader), up to a token starting a comment.
std::vector<std::string_view> Tokens(std::string_view s) {
  std::vector<std::string_view> t;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    t.push_back(s.substr(i, j - i));
    i = j;
  }
  return t;
}

// Calls statement(line text, line number) for every line; lines end at "\n", "\r\n" or "\r", as
// tinyobjloader's safeGetline splits them.
template <typename F>
void ForEachLine(std::string_view text, F statement) {
  std::size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    std::size_t end = pos;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    ++line;
    statement(text.substr(pos, end - pos), line);
    if (end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n') {
      ++end;
    }
    pos = end + 1;
  }
}

// "PATH:LINE: contains a NUL byte (not a text file)" for the first NUL in `text`, else "":
// tinyobjloader reads names as C strings, so a NUL would cut a name short for it and not for
// the validation pass.
std::string NulByte(const std::string& path, std::string_view text) {
  const std::size_t at = text.find('\0');
  if (at == std::string_view::npos) return {};
  int line = 0;
  ForEachLine(text.substr(0, at + 1), [&](std::string_view, int l) { line = l; });
  return path + ":" + std::to_string(line) + ": contains a NUL byte (not a text file)";
}

// 'text' (built by appending: GCC 12 -O3 warns falsely, -Wrestrict, on "'" + std::string).
std::string Quoted(std::string_view text) {
  std::string r(1, '\'');
  r.append(text);
  r += '\'';
  return r;
}

// A whole token as a double, correctly rounded (std::from_chars; an underflow gives the rounded
// tiny value). Returns an empty string or the reason it is not a finite number.
std::string ParseDouble(std::string_view tok, double& v) {
  std::string_view s = tok;
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec == std::errc::invalid_argument || ptr != s.data() + s.size()) {
    return Quoted(tok) + " is not a number";
  }
  if (ec == std::errc::result_out_of_range) {
    v = std::strtod(std::string(s).c_str(), nullptr);  // 0 or subnormal, or +-HUGE_VAL
  }
  if (!std::isfinite(v)) {
    return Quoted(tok) + " is not finite (NaN, infinite or beyond the range of double)";
  }
  return {};
}

// The file names of a `mtllib` line, as tinyobjloader reads them: the rest of the line, split at
// spaces, '\\' escaping a space, up to a name starting a comment.
std::vector<std::string> MtllibNames(std::string_view text) {
  const std::size_t at = text.find("mtllib") + 6;
  std::vector<std::string> names;
  std::string cur;
  bool escape = false;
  for (std::size_t i = at; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ' ';
    if (escape) {
      cur += c;
      escape = false;
    } else if (c == '\\') {
      escape = true;
    } else if (c == ' ' || c == '\t') {
      if (!cur.empty() && cur[0] == '#') break;
      if (!cur.empty()) names.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return names;
}

// What the validation pass finds (see obj.h).
struct ScanFace {
  int line = 0;
  std::vector<std::size_t> v;  // 0-based vertex indices
};
struct Scan {
  std::vector<Vec3> vertices;
  std::vector<ScanFace> faces;
  std::vector<std::pair<int, std::vector<std::string>>> mtllibs;  // line, file names
  std::vector<std::pair<int, std::string>> usemtls;               // line, material name
  std::vector<std::string> warnings;
};

class Scanner {
 public:
  explicit Scanner(std::string path) : path_(std::move(path)) {}

  Scan Run(std::string_view text) {
    ForEachLine(text, [this](std::string_view l, int line) { Statement(l, line); });
    return std::move(scan_);
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& why) const {
    throw Error(ErrorCode::kBadFile, path_ + ":" + std::to_string(line) + ": " + why);
  }

  double Number(std::string_view tok, int line, const char* what) const {
    double v = 0.0;
    const std::string why = ParseDouble(tok, v);
    if (!why.empty()) Fail(line, std::string(what) + ": " + why);
    return v;
  }

  // One component of a face's vertex reference: a nonzero integer.
  long Index(std::string_view tok, std::string_view ref, int line) const {
    std::string_view s = tok;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    long v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || v == 0)
      BadReference(ref, line);
    return v;
  }
  [[noreturn]] void BadReference(std::string_view ref, int line) const {
    Fail(line, "malformed face: '" + std::string(ref) +
                   "' is not a vertex reference (v, v/vt, v//vn or v/vt/vn, nonzero integers)");
  }

  void Statement(std::string_view text, int line) {
    std::vector<std::string_view> t = Tokens(text);
    if (t.empty() || t[0][0] == '#') return;
    // Trailing comments.
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i][0] == '#') {
        if (t[0] == "f") Fail(line, "a comment after a face's vertices is not supported");
        t.resize(i);
        break;
      }
    }
    const std::string_view key = t[0];
    if (key == "v") {
      Vertex(t, line);
    } else if (key == "vn" || key == "vt" || key == "vp") {
      if (t.size() < 2 || t.size() > 4) Fail(line, "malformed '" + std::string(key) + "'");
      for (std::size_t k = 1; k < t.size(); ++k) Number(t[k], line, "vn/vt/vp");
    } else if (key == "f") {
      Face(t, line);
    } else if (key == "usemtl") {
      if (t.size() < 2) Fail(line, "usemtl without a material name");
      scan_.usemtls.emplace_back(line, std::string(t[1]));
    } else if (key == "mtllib") {
      std::vector<std::string> names = MtllibNames(text);
      if (names.empty()) Fail(line, "mtllib without a file name");
      scan_.mtllibs.emplace_back(line, std::move(names));
    } else if (key == "o" || key == "g" || key == "s" || key == "l" || key == "p" || key == "t" ||
               key == "vw") {
      // Structure or elements without area; nothing to check here.
    } else if (key == "cstype" || key == "deg" || key == "bmat" || key == "step" || key == "curv" ||
               key == "curv2" || key == "surf" || key == "parm" || key == "trim" || key == "hole" ||
               key == "scrv" || key == "sp" || key == "end" || key == "con") {
      Fail(line, "free-form geometry ('" + std::string(key) + "') is not supported");
    } else if (key == "mg" || key == "bevel" || key == "c_interp" || key == "d_interp" ||
               key == "lod" || key == "usemap" || key == "maplib" || key == "shadow_obj" ||
               key == "trace_obj" || key == "ctech" || key == "stech") {
      if (warned_.insert(std::string(key)).second) {
        scan_.warnings.push_back(path_ + ":" + std::to_string(line) + ": '" + std::string(key) +
                                 "' ignored (display attribute)");
      }
    } else {
      Fail(line, "unknown statement '" + std::string(key) + "'");
    }
  }

  void Vertex(const std::vector<std::string_view>& t, int line) {
    const std::size_t m = t.size() - 1;
    if (m != 3 && m != 4 && m != 6 && m != 7) {
      Fail(line,
           "malformed vertex: expected x y z [w] [r g b], got " + std::to_string(m) + " values");
    }
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = Number(t[1 + k], line, "vertex");
    for (std::size_t k = 4; k <= m; ++k) Number(t[k], line, "vertex");
    scan_.vertices.push_back(p);
  }

  void Face(const std::vector<std::string_view>& t, int line) {
    ScanFace f;
    f.line = line;
    const long nv = static_cast<long>(scan_.vertices.size());
    for (std::size_t k = 1; k < t.size(); ++k) {
      const std::string_view ref = t[k];
      std::vector<std::string_view> parts;
      for (std::size_t a = 0;;) {
        const std::size_t b = ref.find('/', a);
        parts.push_back(
            ref.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
        if (b == std::string_view::npos) break;
        a = b + 1;
      }
      // v | v/vt | v//vn | v/vt/vn
      if (parts.size() > 3 || (parts.size() == 2 && parts[1].empty())) BadReference(ref, line);
      const long v = Index(parts[0], ref, line);
      if (parts.size() >= 2 && !parts[1].empty()) Index(parts[1], ref, line);
      if (parts.size() == 3) Index(parts[2], ref, line);
      const long resolved = v > 0 ? v - 1 : nv + v;
      if (resolved < 0 || resolved >= nv) {
        Fail(line, "face vertex '" + std::string(ref) + "' refers to no vertex (" +
                       std::to_string(nv) + " defined so far)");
      }
      f.v.push_back(static_cast<std::size_t>(resolved));
    }
    if (f.v.size() < 3) {
      Fail(line, "face " + std::to_string(scan_.faces.size()) + ": fewer than 3 vertices");
    }
    if (f.v.size() > kMaxFaceVertices) {
      Fail(line, "face " + std::to_string(scan_.faces.size()) + ": more than " +
                     std::to_string(kMaxFaceVertices) + " vertices (not supported)");
    }
    scan_.faces.push_back(std::move(f));
  }

  std::string path_;
  Scan scan_;
  std::set<std::string> warned_;
};

// Reads MTL files for tinyobjloader, resolving names against the OBJ's folder, recording which
// ones were found, and reading `Kd` / `Ke` itself (correctly rounded, with line numbers; the MTL
// rule "Kd r" = "Kd r r r"). tinyobjloader gets each line with trailing blanks removed (it would
// keep them in a `newmtl` name). Errors are kept and reported after tinyobjloader returns.
class MtlReader : public tinyobj::MaterialReader {
 public:
  struct Scanned {
    std::string name;
    Vec3 kd{0.0}, ke{0.0};
    SourceLocation where;  // the newmtl line
  };

  explicit MtlReader(fs::path dir) : dir_(std::move(dir)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* map, std::string* warn, std::string* err) override {
    fs::path p(name);
    if (p.is_relative()) p = dir_ / p;
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      // A folder opens as an empty stream: refuse it here, reported with its mtllib line.
      tried_[name] = p.string();
      folders_.insert(name);
      return false;
    }
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      tried_[name] = p.string();
      return false;
    }
    std::ostringstream raw;
    raw << in.rdbuf();
    if (in.bad()) {
      if (error_.empty()) error_ = p.string() + ": read error";
      return false;
    }
    if (const std::string nul = NulByte(p.string(), raw.str()); !nul.empty()) {
      if (error_.empty()) error_ = nul;
      return false;
    }
    std::string text;
    ForEachLine(raw.str(), [&](std::string_view l, int) {
      while (!l.empty() && (l.back() == ' ' || l.back() == '\t')) l.remove_suffix(1);
      text.append(l);
      text += '\n';
    });
    const std::size_t before = scanned_.size();
    ForEachLine(text, [&](std::string_view l, int line) {
      if (error_.empty()) ScanLine(p.string(), l, line);
    });
    // A file without a newmtl (empty, or comments only: any other line before the first newmtl
    // is an error) defines nothing; tinyobjloader would add an unnamed material for it, which no
    // usemtl can name and the validation pass does not know.
    if (scanned_.size() > before) {
      std::istringstream stream(text);
      tinyobj::LoadMtl(map, materials, &stream, warn, err);
    }
    loaded_.insert(name);
    return true;
  }
  bool Loaded(const std::string& name) const { return loaded_.count(name) > 0; }
  bool Folder(const std::string& name) const { return folders_.count(name) > 0; }
  std::string Tried(const std::string& name) const {
    const auto it = tried_.find(name);
    return it == tried_.end() ? name : it->second;
  }
  const std::string& error() const { return error_; }
  const std::vector<Scanned>& scanned() const { return scanned_; }

 private:
  // One MTL line: starts a material (newmtl) or reads its Kd / Ke; sets error_ on bad input.
  void ScanLine(const std::string& file, std::string_view l, int line) {
    std::vector<std::string_view> t = Tokens(l);
    if (t.empty()) return;
    if (t[0] == "newmtl" && t.size() >= 2) {
      // As tinyobjloader: the name is the rest of the line after the ONE whitespace character
      // that follows "newmtl" (further leading whitespace belongs to the name).
      std::string_view n = l.substr(l.find("newmtl") + 6);
      if (!n.empty() && (n.front() == ' ' || n.front() == '\t')) n.remove_prefix(1);
      scanned_.push_back(Scanned{std::string(n), Vec3(0.0), Vec3(0.0), SourceLocation{file, line}});
      return;
    }
    const std::string where = file + ":" + std::to_string(line) + ": " + std::string(t[0]) + ": ";
    if (scanned_.empty() && t[0][0] != '#') {
      // tinyobjloader starts an unnamed material for it, which no usemtl can name.
      error_ = file + ":" + std::to_string(line) + ": '" + std::string(t[0]) +
               "' before the first newmtl (it belongs to no material)";
      return;
    }
    if (t[0] != "Kd" && t[0] != "Ke") return;
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i][0] == '#') t.resize(i);
    }
    if (t.size() != 2 && t.size() != 4) {
      error_ = where + "expected r [g b]" +
               (t.size() > 1 && (t[1] == "spectral" || t[1] == "xyz")
                    ? " ('" + std::string(t[1]) + "' colours are not supported)"
                    : "");
      return;
    }
    Vec3 c;
    for (int k = 0; k < 3; ++k) {
      const std::string why = ParseDouble(t[t.size() == 2 ? 1 : 1 + k], c[k]);
      if (!why.empty()) {
        error_ = where + why;
        return;
      }
    }
    if (c.x < 0 || c.y < 0 || c.z < 0) {
      error_ = where + "negative value (Kd and Ke must be non-negative)";
      return;
    }
    if (t[0] == "Kd" && (c.x > 1 || c.y > 1 || c.z > 1)) {
      error_ = where + "value above 1 (a diffuse reflectance is in [0, 1])";
      return;
    }
    (t[0] == "Kd" ? scanned_.back().kd : scanned_.back().ke) = c;
  }

  fs::path dir_;
  std::set<std::string> loaded_;
  std::set<std::string> folders_;  // names that resolved to a folder
  std::map<std::string, std::string> tried_;
  std::vector<Scanned> scanned_;
  std::string error_;
};

// The whole file, without a UTF-8 byte order mark.
std::string ReadText(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw Error(ErrorCode::kBadFile, path + ": is a folder, not an OBJ file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kBadFile, path + ": cannot open the file (" +
                                         std::error_code(errno, std::generic_category()).message() +
                                         ")");
  }
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(ErrorCode::kBadFile, path + ": read error");
  std::string text = s.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  if (const std::string nul = NulByte(path, text); !nul.empty()) {
    throw Error(ErrorCode::kBadFile, nul);
  }
  return text;
}

// What tinyobjloader reads from the same bytes.
struct TinyObj {
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
};

// Runs tinyobjloader on `text` (MTL files through `reader`); its warnings, except those about
// missing materials (reported with their lines by CheckMaterialReferences), go to `warnings`.
TinyObj RunTinyObj(const std::string& path, const std::string& text, MtlReader& reader,
                   std::vector<std::string>& warnings) {
  TinyObj out;
  tinyobj::attrib_t attrib;
  std::string warn, err;
  std::istringstream stream(text);
  const bool ok = tinyobj::LoadObj(&attrib, &out.shapes, &out.materials, &warn, &err, &stream,
                                   &reader, /*triangulate=*/false,
                                   /*default_vcols_fallback=*/false);
  if (!ok || !err.empty()) {
    std::string e = err;
    while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
    throw Error(ErrorCode::kBadFile, path + ": tinyobjloader: " + (e.empty() ? "failed" : e));
  }
  std::istringstream w(warn);
  std::string l;
  while (std::getline(w, l)) {
    if (l.empty() || l == "." || l.find("not found") != std::string::npos ||
        l.find("Failed to load material file") != std::string::npos) {
      continue;
    }
    warnings.push_back(path + ": tinyobjloader: " + l);
  }
  return out;
}

// The scene's materials: tinyobjloader's list (whose indices its faces use), with Kd / Ke and
// the newmtl line as read by the reader. Returns the index of each name (the first one wins).
std::map<std::string, int> CollectMaterials(const std::string& path, const TinyObj& tiny,
                                            const MtlReader& reader, Scene& scene) {
  if (!reader.error().empty()) throw Error(ErrorCode::kBadFile, reader.error());
  if (reader.scanned().size() != tiny.materials.size()) {
    throw Error(ErrorCode::kBadFile,
                path + ": internal: tinyobjloader read " + std::to_string(tiny.materials.size()) +
                    " materials, the validation pass " + std::to_string(reader.scanned().size()));
  }
  std::map<std::string, int> by_name;
  for (std::size_t i = 0; i < tiny.materials.size(); ++i) {
    const MtlReader::Scanned& m = reader.scanned()[i];
    if (m.name != tiny.materials[i].name) {
      throw Error(ErrorCode::kBadFile, m.where.file + ": internal: tinyobjloader read material '" +
                                           tiny.materials[i].name + "', the validation pass '" +
                                           m.name + "'");
    }
    by_name.emplace(m.name, static_cast<int>(scene.materials.size()));
    scene.materials.push_back(Material{m.name, m.kd, m.ke, false, m.where});
  }
  return by_name;
}

// Every mtllib line found one of its files, every usemtl names a loaded material: else an error
// with the line, or under allow_missing_materials a warning (the faces get material -1).
void CheckMaterialReferences(const std::string& path, const Scan& scan, const MtlReader& reader,
                             const std::map<std::string, int>& by_name, const LoadOptions& options,
                             Scene& scene) {
  const auto missing = [&](int line, const std::string& why) {
    const std::string msg = path + ":" + std::to_string(line) + ": " + why;
    if (!options.allow_missing_materials) throw Error(ErrorCode::kBadFile, msg);
    scene.warnings.push_back(msg + " (its faces get Kd = Ke = 0)");
  };
  std::string libraries;
  for (const auto& [line, names] : scan.mtllibs) {
    bool found = false;
    for (const std::string& n : names) found = found || reader.Loaded(n);
    if (!found) {
      // "material library 'a.mtl' not found", "... 'm.mtl' is a folder", or each name's reason.
      std::string list;
      bool folder = false, all_folders = true;
      for (const std::string& n : names) {
        folder = folder || reader.Folder(n);
        all_folders = all_folders && reader.Folder(n);
      }
      for (const std::string& n : names) {
        list += (list.empty() ? "'" : ", '") + reader.Tried(n) + "'";
        if (folder && !all_folders) list += reader.Folder(n) ? " is a folder" : " not found";
      }
      if (!folder) list += " not found";
      if (all_folders) list += names.size() == 1 ? " is a folder" : " are folders";
      missing(line, "material library " + list);
    }
    for (const std::string& n : names) libraries += (libraries.empty() ? "" : ", ") + n;
  }
  for (const auto& [line, name] : scan.usemtls) {
    if (!by_name.count(name)) {
      missing(line, "usemtl '" + name + "': no such material in " +
                        (libraries.empty() ? std::string("any material library (no mtllib)")
                                           : "the material libraries (" + libraries + ")"));
    }
  }
}

// The faces, with the validation pass's coordinates and lines and tinyobjloader's materials,
// after checking that both read the same vertex references.
void BuildFaces(const std::string& path, const Scan& scan, const TinyObj& tiny, Scene& scene) {
  const auto disagree = [&](const std::string& what) {
    throw Error(ErrorCode::kBadFile,
                path + ": internal: tinyobjloader and the validation pass disagree (" + what + ")");
  };
  std::size_t k = 0;
  for (const tinyobj::shape_t& shape : tiny.shapes) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++k) {
      const std::size_t m = shape.mesh.num_face_vertices[f];
      if (k >= scan.faces.size() || scan.faces[k].v.size() != m) {
        disagree("face " + std::to_string(k));
      }
      for (std::size_t i = 0; i < m; ++i) {
        if (static_cast<long>(scan.faces[k].v[i]) != shape.mesh.indices[offset + i].vertex_index) {
          disagree("face " + std::to_string(k) + " at line " + std::to_string(scan.faces[k].line));
        }
      }
      offset += m;
      Face face;
      face.where = SourceLocation{path, scan.faces[k].line};
      for (std::size_t i : scan.faces[k].v) face.vertices.push_back(scan.vertices[i]);
      const int mat = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      face.material = mat >= 0 && mat < static_cast<int>(scene.materials.size()) ? mat : -1;
      scene.faces.push_back(std::move(face));
    }
  }
  if (k != scan.faces.size()) disagree("face count");
}

}  // namespace

namespace internal {

Scene ReadObj(const std::string& path, const LoadOptions& options) {
  CheckLoadOptions(options);
  const std::string text = ReadText(path);
  Scene scene;
  scene.source = path;
  Scan scan = Scanner(path).Run(text);
  scene.warnings = std::move(scan.warnings);
  MtlReader reader(fs::path(path).parent_path());
  const TinyObj tiny = RunTinyObj(path, text, reader, scene.warnings);
  const std::map<std::string, int> by_name = CollectMaterials(path, tiny, reader, scene);
  CheckMaterialReferences(path, scan, reader, by_name, options, scene);
  BuildFaces(path, scan, tiny, scene);
  for (std::size_t k = 0; k < scene.faces.size(); ++k) {
    ValidateFace(scene.faces[k], k, options, scene.warnings);
  }
  return scene;
}

}  // namespace internal

Scene LoadObj(const std::string& path, const LoadOptions& options) {
  Scene scene = internal::ReadObj(path, options);
  internal::WarnIfNoFaces(scene);
  ApplyMaterialOptions(scene, options);
  return scene;
}

}  // namespace nusselt::scene
