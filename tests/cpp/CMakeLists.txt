find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per concept; each file is a specification of one part of the library.
foreach(name IN ITEMS test_sequence_library test_engine test_persistence test_arm_world test_sensor_layout
                    test_recorder test_chain_search test_bit_statistics)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE becca::core becca::arm GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endforeach()
