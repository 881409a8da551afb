#pragma once
// Text files embedded into the library at build time (core/cmake/embed_files.cmake writes the
// definitions from core/robots/*.urdf; embed_spheres.cmake the sphere table).

#include <cstddef>
#include <string_view>

namespace geodesic::internal {

struct EmbeddedFile {
  const char* name;           // file name without extension, e.g. "panda"
  const unsigned char* data;  // the bytes, followed by a NUL
  size_t size;                // without the NUL

  std::string_view text() const {
    return std::string_view(reinterpret_cast<const char*>(data), size);
  }
};

extern const EmbeddedFile kEmbeddedFiles[];
extern const int kEmbeddedFileCount;

// One collision sphere of a built-in arm (core/cmake/embed_spheres.cmake writes the table from
// core/robots/collision/*_spheres.json): centre in the link's frame and radius, metres.
struct EmbeddedSphere {
  const char* robot;  // "panda", "ur5", "iiwa14"
  const char* link;
  double x, y, z, radius;
};

extern const EmbeddedSphere kEmbeddedSpheres[];
extern const int kEmbeddedSphereCount;

}  // namespace geodesic::internal
