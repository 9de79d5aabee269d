# A C++ program using an installed becca-cpp (see README, "Using the C++ library"):
#   cmake --install <build> --prefix <prefix>
#   cmake -S examples/cpp -B build/consumer -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build/consumer && ./build/consumer/reach_controller --iterations 2000
#   ./build/consumer/random_stream 10 3   (numpy's default_rng(10).random(3), from C++)
#   ./build/consumer/reach_default --seed 10 --scale 0.2   (= becca reach --agent default --seeds 1 --first-seed 10 --scale 0.2)
#   ./build/consumer/agent_file_arm --seed 10 --steps 500 --then 5 --save agent.becca   (the agent file)
cmake_minimum_required(VERSION 3.18)
project(becca_reach_example LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(becca CONFIG REQUIRED)

add_executable(reach_controller reach_controller.cpp)
target_link_libraries(reach_controller PRIVATE becca::core becca::arm)

# becca::agent: the learner's library (numpy's random generator, becca/agent/random.hpp; the Agent,
# becca/agent/agent.hpp).
add_executable(random_stream random_stream.cpp)
target_link_libraries(random_stream PRIVATE becca::agent)

# The paper's reaching protocol with the default agent, in C++ (becca reach --agent default).
add_executable(reach_default reach_default.cpp)
target_link_libraries(reach_default PRIVATE becca::agent becca::arm)

# Saving and loading the Agent (becca/agent/agent_file.hpp): the default agent on the arm, saved
# or loaded mid-run (tests/python/agent/test_native_agent_file.py compares it with Python).
add_executable(agent_file_arm agent_file_arm.cpp)
target_link_libraries(agent_file_arm PRIVATE becca::agent becca::arm)
