#include "depth/model/focus_curve_model.hpp"

#include <cmath>

#include "config/config_error.hpp"

namespace focusdepth {

FocusCurveKernel parse_focus_curve_kernel(const std::string& name) {
  if (name == "normal") return FocusCurveKernel::normal;
  if (name == "lognormal") return FocusCurveKernel::lognormal;
  throw InputError("focus-curve kernel '" + name + "' is not one of normal, lognormal");
}

std::string focus_curve_kernel_name(FocusCurveKernel kernel) {
  return kernel == FocusCurveKernel::normal ? "normal" : "lognormal";
}

}  // namespace focusdepth
