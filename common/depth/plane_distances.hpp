#pragma once
// The focus distances of a sweep's planes, checked the same way by every estimator and by the services that take
// them from the network before anything is allocated for the sweep.
#include <optional>
#include <string>
#include <vector>

namespace focusdepth {

// What is wrong with distance_m as the focus distances of num_planes planes, or nullopt when nothing is: one per plane
// in plane order, each positive and finite, strictly monotonic in either direction (else neighbours in index are
// not neighbours in focus, and refinement between planes means nothing). Empty is fine here (index units); an
// estimator that needs metres says so itself. The text names the plane and reads after "<who>: ".
std::optional<std::string> check_plane_distances(const std::vector<double>& distance_m, int num_planes);

}  // namespace focusdepth
