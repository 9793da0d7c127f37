// One check of a sweep's focus distances for every estimator and for depth_fit's SweepInfo: what it accepts, and
// that each refusal names the plane and the fault.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "depth/plane_distances.hpp"

namespace focusdepth {
namespace {

std::string problem(const std::vector<double>& d, int planes) { return check_plane_distances(d, planes).value_or(""); }

TEST(PlaneDistances, AcceptsMonotonicPositiveDistancesInEitherDirectionAndNone) {
  EXPECT_FALSE(check_plane_distances({0.5, 1.0, 4.0}, 3));
  EXPECT_FALSE(check_plane_distances({4.0, 1.0, 0.5}, 3));
  EXPECT_FALSE(check_plane_distances({2.0}, 1));
  EXPECT_FALSE(check_plane_distances({}, 7));  // index units
}

TEST(PlaneDistances, NamesThePlaneAndTheFault) {
  EXPECT_EQ(problem({1.0, 2.0}, 3), "2 focus distances for 3 planes");
  EXPECT_EQ(problem({1.0, 0.0, 3.0}, 3).rfind("plane 2: focus distance 0", 0), 0u);
  EXPECT_NE(problem({1.0, -2.0, 3.0}, 3).find("is not positive and finite"), std::string::npos);
  EXPECT_EQ(problem({1.0, std::numeric_limits<double>::infinity(), 3.0}, 3).rfind("plane 2:", 0), 0u);
  EXPECT_EQ(problem({1.0, NAN, 3.0}, 3).rfind("plane 2:", 0), 0u);
  EXPECT_EQ(problem({1.0, 2.0, 2.0}, 3), "plane 3: focus distances are not strictly monotonic in plane order");
  EXPECT_EQ(problem({1.0, 3.0, 2.0, 4.0}, 4), "plane 3: focus distances are not strictly monotonic in plane order");
  EXPECT_EQ(problem({4.0, 3.0, 5.0}, 3), "plane 3: focus distances are not strictly monotonic in plane order");
}

}  // namespace
}  // namespace focusdepth
