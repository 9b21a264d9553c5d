# The payload's sensor models: VLP-32C LiDAR, VN-200 IMU, GNSS receiver and NMEA, device clocks,
# the sync board, the cameras (MuJoCo on headless EGL).
sylva_library(sensors
  SOURCES vlp32c.cpp lidar.cpp imu.cpp nmea.cpp gnss.cpp clock.cpp sync_board.cpp egl_context.cpp camera_model.cpp
          camera_shading.cpp camera_image.cpp camera_cull.cpp camera.cpp
  LIBS sylva::flight sylva::world sylva::random sylva::msgs
  PRIVATE_LIBS fmt::fmt GeographicLib::GeographicLib OpenGL::EGL OpenGL::GL)
