# becca::core - the S-Learning Engine: states, goals, the sequence library, learning rules,
# persistence. Header templates over the state width, explicitly instantiated here for the
# widths the Python module carries. No dependency beyond the standard library.
add_library(becca_core STATIC
  src/core/checksum.cpp
  src/core/engine_instantiations.cpp
)
add_library(becca::core ALIAS becca_core)
target_include_directories(becca_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(becca_core PUBLIC cxx_std_17)
set_target_properties(becca_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)

# becca::arm - the World: a two-link human arm on ODE, sensed as the paper's 246-bit state.
add_library(becca_arm STATIC
  src/arm/arm_world.cpp
  src/arm/arm_world_state.cpp
  src/arm/arm_dynamics.cpp
  src/arm/arm_batch.cpp
  src/arm/sensor_layout.cpp
  src/arm/reaching_task.cpp
)
add_library(becca::arm ALIAS becca_arm)
target_include_directories(becca_arm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# ODE stays private (no ODE header leaks into ours); a static library still hands it on to the
# final link, which is why becca-config.cmake recreates PkgConfig::ODE.
target_link_libraries(becca_arm PUBLIC becca_core Eigen3::Eigen PRIVATE PkgConfig::ODE)
set_target_properties(becca_arm PROPERTIES EXPORT_NAME arm POSITION_INDEPENDENT_CODE ON)

# becca::agent - the learner around the Engine (issue 34: the Agent and its Planner, being
# ported from python/becca_cpp/agent.py and planner.py). So far: numpy's seeding and PCG64
# generator (random.hpp), so the C++ learner draws the Python Agent's random stream, the
# Planner's exploration schedule (exploration_schedule.hpp), the Planner (planner.hpp), and four of the Agent's state
# transforms (context_projection.hpp, coarse_record_view.hpp, learned_projection.hpp,
# goal_replay.hpp; header templates, their rule checks in src/agent/), and the Agent itself
# (agent.hpp: AgentConfig with the presets, Agent<W>'s step, goal and reset), and the agent file
# (agent_file.hpp: save / load of a whole Agent, format version 2).
add_library(becca_agent STATIC
  src/agent/random.cpp
  src/agent/exploration_schedule.cpp
  src/agent/coarse_record_view.cpp
  src/agent/learned_projection.cpp
  src/agent/goal_replay.cpp
  src/agent/planner.cpp
  src/agent/agent.cpp
  src/agent/agent_file.cpp
)
add_library(becca::agent ALIAS becca_agent)
target_include_directories(becca_agent PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(becca_agent PUBLIC becca_core)
set_target_properties(becca_agent PROPERTIES EXPORT_NAME agent POSITION_INDEPENDENT_CODE ON)
