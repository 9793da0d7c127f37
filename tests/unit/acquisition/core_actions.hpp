#pragma once
// Looking into the actions AcquisitionCore returns, for the acquisition core's tests.
#include <algorithm>

#include "acquisition_core.hpp"

namespace focusdepth::testing {

inline bool has(const AcquisitionCore::Actions& a, AcquisitionAction::Kind k) {
  return std::any_of(a.begin(), a.end(), [k](const AcquisitionAction& x) { return x.kind == k; });
}

// The first action of kind k, or nullptr.
inline const AcquisitionAction* find(const AcquisitionCore::Actions& a, AcquisitionAction::Kind k) {
  auto it = std::find_if(a.begin(), a.end(), [k](const AcquisitionAction& x) { return x.kind == k; });
  return it == a.end() ? nullptr : &*it;
}

}  // namespace focusdepth::testing
