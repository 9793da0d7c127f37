#pragma once
// acquisition's network sample LensState as its cores take it: reduced to the stepped sequencing's LensReply or the
// continuous link's TriangleState. Apart from the node so that the fuzz targets (tests/fuzz) and the unit tests feed
// received samples through the same conversion as the service.
#include "acquisition/acquisition_core.hpp"
#include "acquisition/continuous_link.hpp"

namespace focusdepth {
namespace msg {
class LensState;
}

LensReply lens_reply_from_sample(const msg::LensState& s);
TriangleState triangle_state_from_sample(const msg::LensState& s);

}  // namespace focusdepth
