// python/src/tinyobjloader.cc — tinyobjloader's implementation, compiled from Debian's header
// (libtinyobjloader-dev) into a static archive so that the Python module does not need
// libtinyobjloader_double.so at run time (python/CMakeLists.txt). Double precision, as the
// shared library scene/ links otherwise.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
