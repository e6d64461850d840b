# One test file per header of common/stack (test_<header>.cpp); stack_loop.hpp is the shared
# in-process lockstep loop.
uuv_add_test(test_stack
  SOURCES test_goal.cpp test_trajectory_generator.cpp test_controller_core.cpp
          test_arming_gate.cpp test_mission_sequencer.cpp test_state_timeout.cpp
          test_goal_schedule.cpp
  LIBS uuv::stack LABELS core)
