// scene/src/readers.h — the readers behind LoadScene (load.h), without the material options:
// each fills a Scene from its source and validates every face (validate.h); LoadScene and the
// public per-format entry points (obj.h, ...) apply ApplyMaterialOptions afterwards, once.
#pragma once

#include <string>

#include "nusselt/scene/load.h"
#include "nusselt/scene/scene.h"

namespace nusselt::scene::internal {

// Throws kBadOption for a planarity tolerance that is not finite and positive.
void CheckLoadOptions(const LoadOptions& options);

// Adds the warning "SOURCE: no faces" to a scene without faces (RequireFaces, load.h, makes it an
// error for the commands that need faces). Every public entry point calls it once, after reading.
void WarnIfNoFaces(Scene& scene);

// obj_loader.cc: the OBJ + MTL reader of obj.h.
Scene ReadObj(const std::string& path, const LoadOptions& options);

// builtin.cc: the built-in scene NAME of builtin.h (kBadOption for an unknown name, listing the
// known ones).
Scene ReadBuiltin(const std::string& name, const LoadOptions& options);

// mitsuba.cc: the Mitsuba XML reader of mitsuba.h.
Scene ReadMitsuba(const std::string& path, const LoadOptions& options);

}  // namespace nusselt::scene::internal
