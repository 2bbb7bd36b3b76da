// scene/src/export.cc — ExportScene (export.h): OBJ + MTL and a Mitsuba XML.
#include "nusselt/scene/export.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include "nusselt/robust/error.h"

namespace nusselt::scene {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// The shortest decimal that reads back as v.
std::string Exact(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) throw Error(ErrorCode::kPrecondition, "ExportScene: number format");
  return std::string(buf, end);
}
std::string Exact(const Vec3& v, const char* sep = " ") {
  return Exact(v.x) + sep + Exact(v.y) + sep + Exact(v.z);
}

bool Finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool PlainName(const std::string& s) {
  if (s.empty() || s == "." || s == ".." || s.size() > 200) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// `s` with every character that is not a letter, digit, '_' or '-' replaced by '_'.
std::string Safe(const std::string& s) {
  std::string out = s.empty() ? "unnamed" : s;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return out;
}

// Writes text to path through a temporary file renamed into place.
void WriteFile(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(ErrorCode::kBadFile, path.string() + ": cannot write the file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(ErrorCode::kBadFile,
                path.string() + ": cannot write the file (" + ec.message() + ")");
  }
}

// The OBJ text of `faces` (indices into scene.faces), vertices shared, with `usemtl NAME`
// before each run of one material when `names` is given.
std::string ObjText(const Scene& scene, const std::vector<std::size_t>& faces,
                    const std::string& header, const std::vector<std::string>* names) {
  std::map<std::tuple<double, double, double>, std::size_t> index;
  std::ostringstream v, f;
  int current = -2;
  for (std::size_t k : faces) {
    const Face& face = scene.faces[k];
    if (names && face.material != current) {
      current = face.material;
      f << "usemtl " << (*names)[static_cast<std::size_t>(current + 1)] << "\n";
    }
    f << "f";
    for (const Vec3& p : face.vertices) {
      const auto [it, fresh] = index.emplace(std::make_tuple(p.x, p.y, p.z), index.size() + 1);
      if (fresh) v << "v " << Exact(p) << "\n";
      f << " " << it->second;
    }
    f << "\n";
  }
  return header + v.str() + f.str();
}

}  // namespace

ExportedFiles ExportScene(const Scene& scene, const std::string& dir,
                          const ExportOptions& options) {
  if (!PlainName(options.name)) {
    throw Error(ErrorCode::kBadOption, "export: the name '" + options.name +
                                           "' is not a plain file name (letters, digits, '.', "
                                           "'_', '-')");
  }
  for (std::size_t k = 0; k < scene.faces.size(); ++k) {
    for (const Vec3& p : scene.faces[k].vertices) {
      if (!Finite(p)) {
        throw Error(ErrorCode::kNonFiniteInput,
                    "export: face " + std::to_string(k) + " has a non-finite vertex");
      }
    }
    const int m = scene.faces[k].material;
    if (m < -1 || m >= static_cast<int>(scene.materials.size())) {
      throw Error(ErrorCode::kPrecondition,
                  "export: face " + std::to_string(k) + " has no material " + std::to_string(m));
    }
  }
  for (const Material& m : scene.materials) {
    if (!Finite(m.reflectance) || !Finite(m.emission)) {
      throw Error(ErrorCode::kNonFiniteInput,
                  "export: material '" + m.name + "' has a non-finite reflectance or emission");
    }
  }

  // Material names, unique: names[0] for material -1 ("none"), names[m + 1] for material m.
  std::vector<std::string> names;
  std::set<std::string> taken;
  const auto unique = [&](std::string base) {
    for (char& c : base) {
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') c = '_';
    }
    if (base.empty()) base = "unnamed";
    std::string n = base;
    for (int i = 2; taken.count(n); ++i) n = base + "_" + std::to_string(i);
    taken.insert(n);
    return n;
  };
  names.push_back(unique("none"));
  for (const Material& m : scene.materials) names.push_back(unique(m.name));
  const auto material = [&](int m) {
    return m < 0 ? Material{"none", Vec3(0.0), Vec3(0.0), false, {}}
                 : scene.materials[static_cast<std::size_t>(m)];
  };

  const fs::path folder(dir);
  const fs::path meshes = folder / (options.name + "-meshes");
  ExportedFiles out;
  out.obj = (folder / (options.name + ".obj")).string();
  out.mtl = (folder / (options.name + ".mtl")).string();
  out.xml = (folder / (options.name + ".xml")).string();
  // Faces per material, in scene order; materials in order of first use.
  std::vector<int> used;
  std::map<int, std::vector<std::size_t>> by_material;
  for (std::size_t k = 0; k < scene.faces.size(); ++k) {
    const int m = scene.faces[k].material;
    if (!by_material.count(m)) used.push_back(m);
    by_material[m].push_back(k);
  }
  std::vector<std::string> mesh_names;
  for (int m : used) {
    mesh_names.push_back(std::to_string(m + 1) + "-" +
                         Safe(names[static_cast<std::size_t>(m + 1)]) + ".obj");
    out.meshes.push_back((meshes / mesh_names.back()).string());
  }

  std::error_code ec;
  fs::create_directories(meshes, ec);
  if (ec || !fs::is_directory(meshes)) {
    throw Error(ErrorCode::kBadFile, meshes.string() + ": cannot create the folder" +
                                         (ec ? " (" + ec.message() + ")" : ""));
  }
  if (!options.overwrite) {
    std::vector<std::string> all = {out.obj, out.mtl, out.xml};
    all.insert(all.end(), out.meshes.begin(), out.meshes.end());
    for (const std::string& p : all) {
      if (fs::exists(p, ec)) {
        throw Error(ErrorCode::kBadFile, p + ": exists (give --force to replace it)");
      }
    }
  }

  const std::string source = "# nusselt export of " + scene.source + "\n";
  // OBJ + MTL.
  std::vector<std::size_t> all_faces(scene.faces.size());
  for (std::size_t k = 0; k < all_faces.size(); ++k) all_faces[k] = k;
  WriteFile(out.obj,
            ObjText(scene, all_faces, source + "mtllib " + options.name + ".mtl\n", &names));
  std::ostringstream mtl;
  mtl << source << "# Kd: diffuse reflectance; Ke: emission (radiosity of the front side, "
      << "W m^-2)\n";
  for (int m = -1; m < static_cast<int>(scene.materials.size()); ++m) {
    if (m < 0 && !by_material.count(-1)) continue;
    const Material mat = material(m);
    mtl << "\nnewmtl " << names[static_cast<std::size_t>(m + 1)] << "\n";
    if (mat.two_sided) mtl << "# two-sided (load with --two-sided)\n";
    mtl << "Kd " << Exact(mat.reflectance) << "\nKe " << Exact(mat.emission) << "\n";
  }
  WriteFile(out.mtl, mtl.str());

  // Mitsuba XML and its meshes.
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!-- nusselt export of " << scene.source
      << ": diffuse BSDFs, area emitters of radiance E / pi -->\n<scene version=\"0.6.0\">\n";
  if (scene.camera) {
    const Camera& c = *scene.camera;
    xml << "  <sensor type=\"perspective\">\n"
        << "    <float name=\"fov\" value=\"" << Exact(c.vertical_fov_degrees) << "\"/>\n"
        << "    <string name=\"fovAxis\" value=\"y\"/>\n"
        << "    <transform name=\"toWorld\">\n"
        << "      <lookat origin=\"" << Exact(c.eye, ", ") << "\" target=\""
        << Exact(c.look_at, ", ") << "\" up=\"" << Exact(c.up, ", ") << "\"/>\n"
        << "    </transform>\n";
    if (c.width > 0 && c.height > 0) {
      xml << "    <film type=\"hdrfilm\">\n"
          << "      <integer name=\"width\" value=\"" << c.width << "\"/>\n"
          << "      <integer name=\"height\" value=\"" << c.height << "\"/>\n"
          << "    </film>\n";
    }
    xml << "  </sensor>\n";
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    const int m = used[i];
    const Material mat = material(m);
    WriteFile(
        out.meshes[i],
        ObjText(scene, by_material[m],
                source + "# material " + names[static_cast<std::size_t>(m + 1)] + "\n", nullptr));
    const std::string diffuse = "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"" +
                                Exact(mat.reflectance, ", ") + "\"/></bsdf>";
    xml << "  <!-- " << names[static_cast<std::size_t>(m + 1)] << " -->\n"
        << "  <shape type=\"obj\">\n"
        << "    <string name=\"filename\" value=\"" << options.name << "-meshes/" << mesh_names[i]
        << "\"/>\n"
        << "    " << (mat.two_sided ? "<bsdf type=\"twosided\">" + diffuse + "</bsdf>" : diffuse)
        << "\n";
    if (mat.emission != Vec3(0.0)) {
      xml << "    <emitter type=\"area\"><rgb name=\"radiance\" value=\""
          << Exact(mat.emission / kPi, ", ") << "\"/></emitter>\n";
    }
    xml << "  </shape>\n";
  }
  xml << "</scene>\n";
  WriteFile(out.xml, xml.str());
  return out;
}

}  // namespace nusselt::scene
