// A name -> factory registry for one extension point (energy terms, guidance strategies,
// refiners, occupancy predictors, planners). Populated by explicit RegisterBuiltinX(Registry&)
// calls, never by static initialisers (which silently break in static libraries).
//
//   Registry<EnergyTerm, const EnergyContext&, const ConfigNode&> energies("energy term");
//   energies.Register("grid", "dense cost-volume energy", [](auto& ctx, auto& cfg) {...});
//   auto term = energies.Create("grid", ctx, cfg);  // unknown name: error naming the near miss
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/near_miss.h"

namespace g2dp {

template <typename Interface, typename... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Interface>(Args...)>;

  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  // Registers a factory; registering a name twice is an error.
  void Register(const std::string& name, std::string doc, Factory factory) {
    if (entries_.count(name))
      throw std::invalid_argument(kind_ + " '" + name + "' registered twice");
    entries_[name] = Entry{std::move(doc), std::move(factory)};
  }

  bool Contains(const std::string& name) const { return entries_.count(name) > 0; }

  std::unique_ptr<Interface> Create(const std::string& name, Args... args) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
      throw std::invalid_argument("unknown " + kind_ + " '" + name + "'" +
                                  DidYouMean(name, Names()) + "; known: " + JoinNames(Names()));
    }
    return it->second.factory(std::forward<Args>(args)...);
  }

  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, entry] : entries_) names.push_back(name);
    return names;
  }
  const std::string& Doc(const std::string& name) const { return entries_.at(name).doc; }
  const std::string& kind() const { return kind_; }

 private:
  struct Entry {
    std::string doc;
    Factory factory;
  };
  std::string kind_;
  std::map<std::string, Entry> entries_;
};

}  // namespace g2dp
