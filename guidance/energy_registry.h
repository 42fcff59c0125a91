// The energy-term registry and building a weighted sum of terms from config.
//
// A term list in YAML (guidance.terms, or a refiner's energy list):
//
//   terms:
//     - {name: grid, weight: 1.0, options: {aggregation: topk, k: 15}}
//     - {name: comfort, weight: 0.1}
//
// `options` is parsed by the term's own Options (unknown keys are errors naming the near miss).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/energy.h"
#include "core/registry.h"
#include "guidance/energy_context.h"

namespace g2dp {

using EnergyRegistry = Registry<EnergyTerm, const EnergyContext&, const ConfigNode&>;

// grid, sparse, drivable_area, route, speed_limit, comfort.
void RegisterBuiltinEnergies(EnergyRegistry& registry);

// One entry of a term list.
struct EnergyTermSpec {
  std::string name;
  double weight = 1.0;
  ConfigNode options;  // the term's own options (an empty map: defaults)
};

// Reads a YAML sequence of {name, weight, options} maps. Throws ConfigError naming the entry when
// it is not a map, has unknown keys, lacks a name, names a term `registry` does not know, or has a
// non-finite weight. A null node is an empty list.
std::vector<EnergyTermSpec> ReadEnergyTermSpecs(const ConfigNode& list,
                                                const EnergyRegistry& registry);

// The terms built from `context`, weighted. Throws what the term factories throw (bad options,
// a context lacking what a term needs).
std::unique_ptr<WeightedSum> BuildWeightedSum(const EnergyRegistry& registry,
                                              const EnergyContext& context,
                                              const std::vector<EnergyTermSpec>& specs);

}  // namespace g2dp
