// String conversions of the injection form (see sampler_hook.h).
#include "guidance/sampler_hook.h"

#include <stdexcept>

#include "core/near_miss.h"

namespace g2dp {

const char* InjectionFormToString(InjectionForm form) {
  switch (form) {
    case InjectionForm::kX0StraightThrough:
      return "x0_straight_through";
    case InjectionForm::kBackprop:
      return "backprop";
  }
  return "unknown";
}

InjectionForm StringToInjectionForm(const std::string& name) {
  if (name == "x0_straight_through") return InjectionForm::kX0StraightThrough;
  if (name == "backprop") return InjectionForm::kBackprop;
  const std::vector<std::string> known = {"x0_straight_through", "backprop"};
  throw std::invalid_argument("unknown injection form '" + name + "'" + DidYouMean(name, known) +
                              "; known: " + JoinNames(known));
}

}  // namespace g2dp
