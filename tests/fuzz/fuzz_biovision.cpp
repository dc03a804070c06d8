// Fuzz target: the Biovision (.bvh) reader on arbitrary text, and what a read motion goes through
// next: the joint mapper, the up-axis and unit guesses, and retargeting onto the motion's own
// skeleton.
#include "fuzz_target.h"
#include "tstn/geometry/motion/biovision.h"
#include "tstn/geometry/motion/joint_map.h"
#include "tstn/geometry/motion/retarget.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors([&] {
    using namespace tstn::geometry;
    const Motion m = parse_biovision(tstn::fuzz::bytes_of(data, size), "fuzz.bvh");
    guess_joint_map(m.skeleton, m.skeleton);
    detect_metres_per_unit(m);
    if (m.num_frames() <= 64) retarget(m, m.skeleton, m.rest_joints(), {});
  });
}
