// Service logic of the distributed stack, free of DDS (umbrella include): every service is
// a thin shell that converts messages to the plain structs of types.hpp, calls one of these
// classes and publishes what it returns.
#pragma once

#include "uuv/stack/arming_gate.hpp"
#include "uuv/stack/controller_core.hpp"
#include "uuv/stack/goal.hpp"
#include "uuv/stack/goal_schedule.hpp"
#include "uuv/stack/mission_sequencer.hpp"
#include "uuv/stack/plan.hpp"
#include "uuv/stack/state_timeout.hpp"
#include "uuv/stack/trajectory_generator.hpp"
#include "uuv/stack/types.hpp"
