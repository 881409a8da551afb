#pragma once
// The 3-D view's files, embedded into the CLI at build time (core/cmake/embed_files.cmake) from
// client/python/geodesic_client/view_assets/: the page template ("page", page.html), the viewer
// ("viewer", viewer.js) and three.js ("three", third_party/three/three.module.min.js). The Python
// package reads the same files at run time, so both write the same page.

#include <cstddef>
#include <string_view>

namespace geodesic::cli::view_assets {

struct EmbeddedFile {
  const char* name;           // file name up to its first dot, e.g. "viewer"
  const unsigned char* data;  // the bytes, followed by a NUL
  size_t size;                // without the NUL

  std::string_view text() const {
    return std::string_view(reinterpret_cast<const char*>(data), size);
  }
};

extern const EmbeddedFile kEmbeddedFiles[];
extern const int kEmbeddedFileCount;

/// The embedded file `name` ("page", "viewer", "three"); empty when there is none.
std::string_view Find(std::string_view name);

}  // namespace geodesic::cli::view_assets
