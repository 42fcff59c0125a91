// RegisterBuiltinRefiners: every refiner this folder ships, by name (see refiner.h).
#include "refine/ipopt_refiner.h"
#include "refine/nlopt_refiner.h"
#include "refine/pdm_refiner.h"
#include "refine/refiner.h"

namespace g2dp {

void RegisterBuiltinRefiners(RefinerRegistry& registry) {
  registry.Register("none", "no refinement: the sample is returned unchanged",
                    [](const ConfigNode& node) -> std::unique_ptr<Refiner> {
                      if (!node.Keys().empty()) {
                        throw ConfigError(node.Where(node.Keys().front()) +
                                          " is not a known option (the none refiner has none)");
                      }
                      return std::make_unique<NoneRefiner>();
                    });
  registry.Register("ipopt", "trajectory NLP solved by Ipopt (interior point, L-BFGS Hessian)",
                    [](const ConfigNode& node) -> std::unique_ptr<Refiner> {
                      return std::make_unique<IpoptRefiner>(ReadOptions<IpoptRefinerOptions>(node));
                    });
  registry.Register("nlopt", "the same trajectory NLP through NLopt (SLSQP or L-BFGS penalty)",
                    [](const ConfigNode& node) -> std::unique_ptr<Refiner> {
                      return std::make_unique<NloptRefiner>(ReadOptions<NloptRefinerOptions>(node));
                    });
  registry.Register("pdm", "PDM-Closed / STR proposal scoring with the evaluation layer's metrics",
                    [](const ConfigNode& node) -> std::unique_ptr<Refiner> {
                      return std::make_unique<PdmRefiner>(ReadOptions<PdmRefinerOptions>(node));
                    });
}

}  // namespace g2dp
