#pragma once
// Text files embedded into the library at build time (core/cmake/embed_files.cmake writes the
// definitions from core/robots/*.urdf).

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

}  // namespace geodesic::internal
