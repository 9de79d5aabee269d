find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 3.0 CONFIG REQUIRED)

pybind11_add_module(_core MODULE
  module.cpp
  bind_params.cpp
  bind_goal.cpp
  bind_library.cpp
  bind_engine.cpp
  bind_persistence.cpp
  bind_bit_statistics.cpp
  bind_world.cpp
  bind_arm_batch.cpp
  bind_arm_geometry.cpp
  bind_random.cpp
  bind_exploration_schedule.cpp
  bind_context_projection.cpp
  bind_coarse_record_view.cpp
  bind_learned_projection.cpp
  bind_goal_replay.cpp
  bind_planner.cpp
  bind_agent.cpp
)
target_link_libraries(_core PRIVATE becca::core becca::arm becca::agent)
target_compile_definitions(_core PRIVATE BECCA_VERSION="${PROJECT_VERSION}")

# The wheel holds only this component: the Python package and the compiled module.
install(TARGETS _core LIBRARY DESTINATION becca_cpp COMPONENT python)
