#include "geodesic/urdf_cache.h"

#include <algorithm>
#include <string_view>
#include <utility>

#include "robots/sha256_internal.h"
#include "robots/urdf_text_internal.h"

namespace geodesic {

namespace {

// Binary digest + the option strings, each length-prefixed so that no two keys can run together.
std::string MakeKey(const std::string& text, const UrdfOptions& o) {
  const internal::Sha256Digest d = internal::Sha256(text);
  std::string key(reinterpret_cast<const char*>(d.data()), d.size());
  for (const std::string* s : {&o.end_effector_link, &o.base_link, &o.name}) {
    key += std::to_string(s->size());
    key += ':';
    key += *s;
  }
  return key;
}

size_t ModelBytes(const SpatialArm& arm) {
  // Bodies (~250 bytes each with their Eigen members), joint records and names.
  size_t bytes = sizeof(SpatialArm) + static_cast<size_t>(arm.dof()) * 320;
  for (const JointInfo& j : arm.joints()) bytes += j.name.size();
  for (const std::string& j : arm.locked_joints()) bytes += j.size() + sizeof(std::string);
  return bytes;
}

}  // namespace

UrdfCache::UrdfCache(size_t max_entries, size_t max_bytes)
    : max_entries_(std::max<size_t>(1, max_entries)), max_bytes_(max_bytes) {}

StatusOr<std::shared_ptr<const SpatialArm>> UrdfCache::Get(const std::string& urdf_xml,
                                                           const UrdfOptions& options) {
  if (options.end_effector_link.empty() || urdf_xml.size() > options.max_bytes) {
    // Let FromUrdf word the error; these are cheap to reject and never cached.
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.misses;
  } else {
    const std::string key = MakeKey(urdf_xml, options);
    {
      std::lock_guard<std::mutex> lock(mu_);
      const auto it = index_.find(key);
      if (it != index_.end() && it->second->text == urdf_xml &&
          it->second->link_tags <= options.max_links) {
        lru_.splice(lru_.begin(), lru_, it->second);
        ++stats_.hits;
        return it->second->arm;
      }
      ++stats_.misses;
    }
    StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(urdf_xml, options);
    if (!arm.ok()) return arm;
    Entry entry{key, urdf_xml, internal::CountLinkTags(urdf_xml), 0, *arm};
    entry.bytes = urdf_xml.size() + key.size() + ModelBytes(**arm);
    if (entry.bytes > max_bytes_) return arm;
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = index_.find(key);
    if (it != index_.end()) {
      // Another thread inserted it meanwhile (or a colliding text holds the slot): replace it.
      stats_.bytes -= it->second->bytes;
      lru_.erase(it->second);
      index_.erase(it);
    }
    lru_.push_front(std::move(entry));
    index_[key] = lru_.begin();
    stats_.bytes += lru_.front().bytes;
    EvictLocked();
    return arm;
  }
  return SpatialArm::FromUrdf(urdf_xml, options);
}

void UrdfCache::EvictLocked() {
  while (!lru_.empty() && (lru_.size() > max_entries_ || stats_.bytes > max_bytes_)) {
    stats_.bytes -= lru_.back().bytes;
    index_.erase(lru_.back().key);
    lru_.pop_back();
    ++stats_.evictions;
  }
}

UrdfCache::Stats UrdfCache::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  Stats s = stats_;
  s.entries = lru_.size();
  return s;
}

void UrdfCache::Clear() {
  std::lock_guard<std::mutex> lock(mu_);
  lru_.clear();
  index_.clear();
  stats_.bytes = 0;
}

}  // namespace geodesic
