sylva_library(sim
  SOURCES mujoco_support.cpp tessellation.cpp primitives.cpp ray_caster.cpp uav.cpp world.cpp
          reference_trajectory.cpp flight_plan.cpp loop_router.cpp controller.cpp flight.cpp
          ground_truth.cpp vlp32c.cpp lidar.cpp imu.cpp nmea.cpp gnss.cpp clock.cpp perturbation.cpp
          egl_context.cpp camera_model.cpp camera.cpp camera_shading.cpp agents.cpp render_model.cpp sync_board.cpp
  LIBS sylva::scenes sylva::system mujoco::mujoco
  PRIVATE_LIBS embree fmt::fmt spdlog::spdlog GeographicLib::GeographicLib OpenGL::EGL OpenGL::GL)
# sqrt without errno, so that the ray-packet loop of primitives.cpp vectorises (results unchanged).
set_source_files_properties(primitives.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
