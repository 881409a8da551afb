#pragma once
// Cheap scans of URDF text done before urdfdom sees it (urdf_parse.cc). Internal to core.

#include <string>

namespace geodesic::internal {

/// Occurrences of "<link" starting an element ("<link>", "<link ", "<link/"); comments count too,
/// so the cap errs on the safe side.
long CountLinkTags(const std::string& s);

/// Maximum element nesting depth, skipping comments, CDATA and processing instructions, without
/// building anything. Malformed text is left for the parser to reject.
int MaxXmlDepth(const std::string& s);

}  // namespace geodesic::internal
