#pragma once
// NameRegistry<Entry>: the one registry behind every seam's "by name" lookup (tasks, agents,
// relabelers, augmentations, methods). Entries register from their own files at static
// initialisation (see the seams' *Registration structs); the registry is a function-local static
// of each seam, so it is built before the first registration whatever the initialisation order.
//
// Listings are ordered by each entry's `order` and then by name, never by link order: built-ins
// give their place in the paper's tables; an entry that gives none (kUnorderedEntry) follows them.
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/util/errors.h"
#include "core/util/nearest_name.h"

namespace skipframe {

constexpr int kUnorderedEntry = 1000000;

template <class Entry>
class NameRegistry {
 public:
  // `what` names an entry in messages ("agent", "relabeler", ...).
  explicit NameRegistry(std::string what) : what_(std::move(what)) {}

  // UsageError when the name is empty or taken.
  void add(const std::string& name, Entry entry, int order = kUnorderedEntry) {
    if (name.empty()) usage_error("a {} cannot be registered without a name", what_);
    if (contains(name)) usage_error("a {} named '{}' is already registered", what_, name);
    const auto position = std::find_if(entries_.begin(), entries_.end(), [&](const std::unique_ptr<Item>& item) {
      return std::make_pair(order, name) < std::make_pair(item->order, item->name);
    });
    // Held by pointer: a reference find() returned stays valid when a later registration inserts.
    entries_.insert(position, std::make_unique<Item>(Item{name, order, std::move(entry)}));
  }

  bool contains(const std::string& name) const {
    return std::any_of(entries_.begin(), entries_.end(), [&](const std::unique_ptr<Item>& item) { return item->name == name; });
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& item : entries_) out.push_back(item->name);
    return out;
  }

  // Position in the listing order (names() index); unknown names sort last.
  int position(const std::string& name) const {
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      if (entries_[i]->name == name) return static_cast<int>(i);
    }
    return static_cast<int>(entries_.size());
  }

  // UsageError naming the unknown name, the nearest known one and all of them.
  const Entry& find(const std::string& name) const {
    for (const auto& item : entries_) {
      if (item->name == name) return item->entry;
    }
    usage_error("unknown {} '{}'{} (known: {})", what_, name, did_you_mean(name, names()), fmt::join(names(), ", "));
  }

  const std::string& what() const { return what_; }

 private:
  struct Item {
    std::string name;
    int order;
    Entry entry;
  };
  std::string what_;
  std::vector<std::unique_ptr<Item>> entries_;
};

}  // namespace skipframe
