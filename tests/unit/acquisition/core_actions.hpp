#pragma once
// Looking into the actions a pure core returns (AcquisitionCore's, ContinuousLink's: a vector of actions with a
// `kind`), for the acquisition tests.
#include <algorithm>

namespace focusdepth::testing {

template <class Actions, class Kind>
bool has(const Actions& a, Kind k) {
  return std::any_of(a.begin(), a.end(), [k](const auto& x) { return x.kind == k; });
}

// The first action of kind k, or nullptr.
template <class Actions, class Kind>
const typename Actions::value_type* find(const Actions& a, Kind k) {
  auto it = std::find_if(a.begin(), a.end(), [k](const auto& x) { return x.kind == k; });
  return it == a.end() ? nullptr : &*it;
}

}  // namespace focusdepth::testing
