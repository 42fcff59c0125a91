// Built-in energy terms by name, and weighted sums from term lists (see energy_registry.h).
#include "guidance/energy_registry.h"

#include <cmath>

#include "guidance/grid_energy.h"
#include "guidance/kinematic_energies.h"
#include "guidance/map_energies.h"
#include "guidance/sparse_energy.h"

namespace g2dp {
namespace {

// A factory that parses the term's Options from config and constructs it from the context.
template <typename Term, typename Make>
EnergyRegistry::Factory Factory(Make make) {
  return [make](const EnergyContext& context, const ConfigNode& config) {
    return std::unique_ptr<EnergyTerm>(make(context, ReadOptions<typename Term::Options>(config)));
  };
}

}  // namespace

void RegisterBuiltinEnergies(EnergyRegistry& registry) {
  registry.Register("grid", "dense cost-volume energy: footprint top-K / mean / max per step",
                    Factory<GridEnergy>([](const EnergyContext& c, const GridEnergy::Options& o) {
                      return new GridEnergy(c.cost_volume, c.vehicle, o);
                    }));
  registry.Register(
      "sparse", "Diffusion Planner's instance collision energy vs oracle / predicted neighbours",
      Factory<SparseCollisionEnergy>(
          [](const EnergyContext& c, const SparseCollisionEnergy::Options& o) {
            return new SparseCollisionEnergy(c, o);
          }));
  registry.Register(
      "drivable_area", "squared distance of footprint corners outside the drivable area",
      Factory<DrivableAreaEnergy>([](const EnergyContext& c, const DrivableAreaEnergy::Options& o) {
        return new DrivableAreaEnergy(c, o);
      }));
  registry.Register("route", "squared lateral distance to the route centreline",
                    Factory<RouteEnergy>([](const EnergyContext& c, const RouteEnergy::Options& o) {
                      return new RouteEnergy(c, o);
                    }));
  registry.Register(
      "speed_limit", "squared hinge on speed over the limit",
      Factory<SpeedLimitEnergy>([](const EnergyContext& c, const SpeedLimitEnergy::Options& o) {
        return new SpeedLimitEnergy(c, o);
      }));
  registry.Register(
      "comfort", "integrated squared acceleration and jerk",
      Factory<ComfortEnergy>([](const EnergyContext&, const ComfortEnergy::Options& o) {
        return new ComfortEnergy(o);
      }));
}

std::vector<EnergyTermSpec> ReadEnergyTermSpecs(const ConfigNode& list,
                                                const EnergyRegistry& registry) {
  std::vector<EnergyTermSpec> specs;
  const YAML::Node& node = list.yaml();
  if (!node || node.IsNull()) return specs;
  if (!node.IsSequence()) {
    throw ConfigError(list.Where("") + " must be a list of {name, weight, options} entries");
  }
  const std::vector<std::string> keys = {"name", "weight", "options"};
  for (size_t i = 0; i < node.size(); ++i) {
    const ConfigNode entry(node[i], list.source(), list.PathOf(std::to_string(i)));
    if (!node[i].IsMap()) throw ConfigError(entry.Where("") + " must be a map");
    for (const std::string& key : entry.Keys()) {
      if (key != "name" && key != "weight" && key != "options") {
        throw ConfigError(entry.Where(key) + " is not a known key" + DidYouMean(key, keys) +
                          "; known: " + JoinNames(keys));
      }
    }
    if (!entry.Has("name")) throw ConfigError(entry.Where("name") + " is missing");
    EnergyTermSpec spec;
    spec.name = config_internal::ReadScalar<std::string>(entry, "name");
    if (!registry.Contains(spec.name)) {
      throw ConfigError(entry.Where("name") + " names an unknown energy term '" + spec.name + "'" +
                        DidYouMean(spec.name, registry.Names()) +
                        "; known: " + JoinNames(registry.Names()));
    }
    if (entry.Has("weight")) spec.weight = config_internal::ReadScalar<double>(entry, "weight");
    if (!std::isfinite(spec.weight)) throw ConfigError(entry.Where("weight") + " must be finite");
    spec.options = entry.Child("options");
    specs.push_back(std::move(spec));
  }
  return specs;
}

std::unique_ptr<WeightedSum> BuildWeightedSum(const EnergyRegistry& registry,
                                              const EnergyContext& context,
                                              const std::vector<EnergyTermSpec>& specs) {
  auto sum = std::make_unique<WeightedSum>();
  for (const EnergyTermSpec& spec : specs) {
    sum->Add(registry.Create(spec.name, context, spec.options), spec.weight);
  }
  return sum;
}

}  // namespace g2dp
