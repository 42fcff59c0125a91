// The energy-term registry, configured term lists, and weighted sums built from them.
//
// A term list in YAML (guidance.terms, or a refiner's energy.terms):
//
//   terms:
//     - {name: grid, weight: 1.0, options: {aggregation: topk, k: 15}}
//     - {name: comfort, weight: 0.1}
//
// Each entry's `options` is parsed by the term's own Options (unknown keys are errors naming the
// near miss) once, when a planner is built: the result is a TermBuilder that holds the typed
// options and declares what the term reads from the context. Per planning call only
// BuildWeightedSum runs, which reads no YAML.
//
// Adding a term: one file guidance/terms/<file>.cc that ends with
//
//   G2DP_ENERGY_TERM_FILE(<file>) {
//     RegisterEnergyTerm<MyTerm>(registry, "my_term", "one line of what it computes");
//   }
//
// where MyTerm has `struct Options` (core/config.h Visit), a constructor
// MyTerm(const EnergyContext&, const Options&) and `static ContextNeeds Needs(const Options&)`.
// The build collects every file of guidance/terms/ into RegisterBuiltinEnergies (a file without
// its G2DP_ENERGY_TERM_FILE function fails to link, naming it). docs/extending.md walks through
// one.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/energy.h"
#include "core/registry.h"
#include "guidance/energy_context.h"

namespace g2dp {

// One configured term: its options parsed and validated; builds the term for one call.
class TermBuilder {
 public:
  virtual ~TermBuilder() = default;
  // What the term reads from the context.
  virtual ContextNeeds needs() const = 0;
  // The term for one planning call. Throws std::invalid_argument when the context lacks what
  // needs() declared.
  virtual std::unique_ptr<EnergyTerm> Build(const EnergyContext& context) const = 0;
};

// name -> TermBuilder from the term's options node (ConfigError on bad options).
using EnergyRegistry = Registry<TermBuilder, const ConfigNode&>;

// The TermBuilder of a term class (see the header comment for what Term provides).
template <typename Term>
class TypedTermBuilder : public TermBuilder {
 public:
  explicit TypedTermBuilder(typename Term::Options options) : options_(std::move(options)) {}
  ContextNeeds needs() const override { return Term::Needs(options_); }
  std::unique_ptr<EnergyTerm> Build(const EnergyContext& context) const override {
    return std::make_unique<Term>(context, options_);
  }

 private:
  typename Term::Options options_;
};

template <typename Term>
void RegisterEnergyTerm(EnergyRegistry& registry, const std::string& name, std::string doc) {
  registry.Register(name, std::move(doc), [](const ConfigNode& options) {
    return std::make_unique<TypedTermBuilder<Term>>(ReadOptions<typename Term::Options>(options));
  });
}

// The registration function of one file of guidance/terms/ (see the header comment).
#define G2DP_ENERGY_TERM_FILE(file) \
  void RegisterEnergyTermFile_##file(::g2dp::EnergyRegistry& registry)

// Every term of guidance/terms/ (grid, sparse, drivable_area, route, speed_limit, comfort,
// pedestrian_clearance, ...).
void RegisterBuiltinEnergies(EnergyRegistry& registry);

// One entry of a term list, its options already parsed.
struct EnergyTermSpec {
  std::string name;
  double weight = 1.0;
  std::shared_ptr<const TermBuilder> builder;
};

// Reads a YAML sequence of {name, weight, options} maps and parses each term's options. Throws
// ConfigError naming the entry when it is not a map, has unknown keys, lacks a name, names a term
// `registry` does not know, has a non-finite weight or bad options. A null node is an empty list.
std::vector<EnergyTermSpec> ReadEnergyTermSpecs(const ConfigNode& list,
                                                const EnergyRegistry& registry);

// The union of what the terms read.
ContextNeeds NeedsOf(const std::vector<EnergyTermSpec>& specs);

// E = sum_i w_i E_i, the terms built from `context`. Throws what the builders throw (a context
// lacking what a term needs).
std::unique_ptr<WeightedSum> BuildWeightedSum(const EnergyContext& context,
                                              const std::vector<EnergyTermSpec>& specs);

}  // namespace g2dp
