// String conversions of the injection form (see sampler_hook.h).
#include "guidance/sampler_hook.h"

#include <stdexcept>

#include "core/near_miss.h"

namespace g2dp {

InjectionForm StringToInjectionForm(const std::string& name) {
  if (name == "x0_straight_through") return InjectionForm::kX0StraightThrough;
  if (name == "backprop") return InjectionForm::kBackprop;
  const std::vector<std::string> known = {"x0_straight_through", "backprop"};
  throw std::invalid_argument("unknown injection form '" + name + "'" + DidYouMean(name, known) +
                              "; known: " + JoinNames(known));
}

}  // namespace g2dp
