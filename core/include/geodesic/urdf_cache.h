#pragma once
// A bounded, thread-safe cache of parsed URDF arms, so that repeated requests with the same URDF
// cost no parse.

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "geodesic/spatial_arm.h"
#include "geodesic/status.h"

namespace geodesic {

/// LRU cache from (URDF text, end_effector_link, base_link, name) to the shared immutable
/// SpatialArm. The key is the SHA-256 of the text plus the three option strings; a hit compares
/// the full text as well, so a hash collision can never return the wrong arm. Bounded both in
/// entries and in bytes (the stored text plus an estimate of the model's size); an entry larger
/// than the byte capacity is returned but not kept. Errors are not cached. Thread-safe: parsing
/// runs outside the lock, so a slow parse never blocks hits on other entries.
class UrdfCache {
 public:
  /// max_entries >= 1; max_bytes: total budget for the stored texts and models.
  explicit UrdfCache(size_t max_entries = 32, size_t max_bytes = 64u << 20);

  /// The arm for (urdf_xml, options): from the cache, or parsed by SpatialArm::FromUrdf and
  /// inserted. options.max_bytes and options.max_links are enforced on hits as well. Errors as
  /// SpatialArm::FromUrdf.
  StatusOr<std::shared_ptr<const SpatialArm>> Get(const std::string& urdf_xml,
                                                  const UrdfOptions& options);

  struct Stats {
    long hits = 0;
    long misses = 0;     ///< lookups that parsed (including failed parses)
    long evictions = 0;  ///< entries dropped to respect the capacity
    size_t entries = 0;
    size_t bytes = 0;
  };
  Stats stats() const;
  void Clear();

 private:
  struct Entry {
    std::string key;  // digest + options, the map's key
    std::string text;
    long link_tags;
    size_t bytes;
    std::shared_ptr<const SpatialArm> arm;
  };
  void EvictLocked();

  const size_t max_entries_;
  const size_t max_bytes_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // most recent first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  Stats stats_;
};

}  // namespace geodesic
