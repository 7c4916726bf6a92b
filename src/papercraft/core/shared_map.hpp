#pragma once
/// A map that threads may read and add to at once: what the pipeline's caches of solved seams
/// and developed parts (kept across its split rounds) are made of.

#include <map>
#include <mutex>
#include <optional>
#include <utility>

namespace papercraft {

template <class K, class V>
class SharedMap {
  public:
    using Key = K;
    using Value = V;

    /// A copy of the value kept for `key`, if any.
    std::optional<V> find(const K& key) const {
        const std::lock_guard<std::mutex> hold(lock_);
        const auto it = values_.find(key);
        if (it == values_.end()) return std::nullopt;
        return it->second;
    }
    /// Keeps `value` for `key` unless one is kept already.
    void insert(K key, V value) {
        const std::lock_guard<std::mutex> hold(lock_);
        values_.emplace(std::move(key), std::move(value));
    }
    size_t size() const {
        const std::lock_guard<std::mutex> hold(lock_);
        return values_.size();
    }

  private:
    mutable std::mutex lock_;
    std::map<K, V> values_;
};

}  // namespace papercraft
