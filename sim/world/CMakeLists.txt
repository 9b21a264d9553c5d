# The world the payload flies through: the forest's exact primitives in Embree (ray casting), the
# MuJoCo physics and render models (with the airframe), tessellation, dynamic agents.
sylva_library(world
  SOURCES mujoco_support.cpp tessellation.cpp primitives.cpp ray_caster.cpp uav.cpp world.cpp agents.cpp
          terrain_tiles.cpp render_model.cpp
  LIBS sylva::scenes sylva::msgs mujoco::mujoco Eigen3::Eigen
  PRIVATE_LIBS embree fmt::fmt spdlog::spdlog)
# sqrt without errno, so that the ray-packet loop of primitives.cpp vectorises (results unchanged).
set_source_files_properties(primitives.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
