#pragma once
// Scene files: a geodesic.v1.Scene in protobuf's JSON mapping (either field-name spelling,
// "half_extents" or "halfExtents"), as `geodesic view --scene FILE.json` reads them.

#include <string>

#include "geodesic/v1/geodesic.pb.h"

namespace geodesic::cli {

/// At most this many obstacles in a scene file.
inline constexpr int kMaxSceneFileObstacles = 4096;

/// Reads and checks a scene file: JSON that parses as a Scene (unknown fields are errors), and
/// obstacles that can be drawn: a non-empty id unique in the scene (at most 128 bytes), exactly
/// one shape, finite coordinates, radii and half extents > 0 (three of them), an orientation of
/// norm 1 (within 1e-6) when given, a half-space normal longer than 1e-9, a finite margin >= 0.
/// On failure returns false with *error naming the file and the field, e.g. "scene.json:
/// obstacles[3].box.half_extents[1] = -0.1: must be finite and > 0".
bool ReadSceneFile(const std::string& path, geodesic::v1::Scene* scene, std::string* error);

/// The checks of ReadSceneFile on a parsed scene; *error names the field ("obstacles[3]...").
bool CheckSceneForDrawing(const geodesic::v1::Scene& scene, std::string* error);

}  // namespace geodesic::cli
