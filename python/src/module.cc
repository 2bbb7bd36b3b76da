// python/src/module.cc — the extension module nusselt._core. The public API is nusselt/__init__.py,
// which shapes arguments and calls these functions; each file registers one part.
#include "bind.h"

NB_MODULE(_core, m) {
  m.doc() =
      "nusselt._core: the C++ libraries of nusselt (robust predicates, the spherical clipper, "
      "scenes and exact irradiance). Use the package nusselt, which checks and broadcasts the "
      "arguments of these functions.";
  nusselt::python::RegisterErrors(m);
  nusselt::python::RegisterPredicates(m);
  nusselt::python::RegisterRegion(m);
  nusselt::python::RegisterScene(m);
}
