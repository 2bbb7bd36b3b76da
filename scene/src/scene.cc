// scene/src/scene.cc — the scene model's small accessors.
#include "nusselt/scene/scene.h"

namespace nusselt::scene {

std::string SourceLocation::ToString() const {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

Vec3 Scene::Reflectance(const Face& f) const {
  const Material* m = MaterialOf(f);
  return m ? m->reflectance : Vec3(0.0);
}

Vec3 Scene::Emission(const Face& f) const {
  const Material* m = MaterialOf(f);
  return m ? m->emission : Vec3(0.0);
}

bool Scene::TwoSided(const Face& f) const {
  const Material* m = MaterialOf(f);
  return m != nullptr && m->two_sided;
}

std::size_t Scene::EmitterCount() const {
  std::size_t n = 0;
  for (const Face& f : faces) {
    const Vec3 e = Emission(f);
    if (e.x > 0.0 || e.y > 0.0 || e.z > 0.0) ++n;
  }
  return n;
}

}  // namespace nusselt::scene
