// A World's spheres and bonds as a Frame (study/store/frame_file.h), with the cyclic test's
// groups named: aggregate, geogrid, loading plate; the parked surcharge raft is left out (it
// is out of the way above the specimen and would hide it in every view).
#pragma once

#include "engine/world.h"
#include "study/store/frame_file.h"

namespace interlock::cyclic {

Frame FrameOf(const World& world, int label);

}  // namespace interlock::cyclic
