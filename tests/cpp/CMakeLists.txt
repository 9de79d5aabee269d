find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per concept; each file is a specification of one part of the library.
foreach(name IN ITEMS test_sequence_library test_engine test_persistence test_arm_world test_sensor_layout
                    test_recorder test_chain_search test_chain_search_reference test_arm_physics
                    test_bit_statistics test_co_activation test_plan_choice_one_pass test_state test_flat_index
                    test_narrowing)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE becca::core becca::arm GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endforeach()

# becca::agent's tests (the learner's library; needs neither the arm nor ODE).
foreach(name IN ITEMS test_random test_exploration_schedule test_planner test_context_projection
                    test_coarse_record_view test_learned_projection test_goal_replay test_agent test_hazard)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE becca::agent GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endforeach()

# The saved states and the width choice, across the three libraries.
add_executable(test_saved_states test_saved_states.cpp)
target_link_libraries(test_saved_states PRIVATE becca::agent becca::arm GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_saved_states TEST_PREFIX "test_saved_states." DISCOVERY_TIMEOUT 60)

# The agent file (agent_file.hpp): save mid-run and continue, on a grid and on the arm.
add_executable(test_agent_file test_agent_file.cpp)
target_link_libraries(test_agent_file PRIVATE becca::agent becca::arm GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_agent_file TEST_PREFIX "test_agent_file." DISCOVERY_TIMEOUT 60)

# The fuzz target of the file parsers (tests/fuzz/fuzz_persistence.cpp), standalone: a bounded
# run over the corpus with the CRC-recomputing mutator is part of ctest (so CI runs it under
# ASan/UBSan); tests/fuzz/run.sh runs a longer campaign.
add_executable(fuzz_persistence ../fuzz/fuzz_persistence.cpp)
target_link_libraries(fuzz_persistence PRIVATE becca::core)
add_test(NAME fuzz_persistence.bounded
         COMMAND fuzz_persistence ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/corpus 1500 1)

# The fuzz target of the C++ agent file reader (tests/fuzz/fuzz_native_agent_file.cpp), the same
# way: a bounded run over tests/fuzz/corpus_native_agent in ctest, a longer one in run.sh.
add_executable(fuzz_native_agent_file ../fuzz/fuzz_native_agent_file.cpp)
target_link_libraries(fuzz_native_agent_file PRIVATE becca::agent)
add_test(NAME fuzz_native_agent_file.bounded
         COMMAND fuzz_native_agent_file ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/corpus_native_agent 600 1)
