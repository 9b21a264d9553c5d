# The message types: the contract between a payload (simulated, recorded or on the wire) and the
# stack. sim/ and hil/ link this, never the stack itself.
sylva_library(msgs
  SOURCES msgs/time.cpp
  LIBS Eigen3::Eigen)

# The system under test. Ground-truth firewall: this library links nothing of ours but the
# messages and includes nothing from sim/, scenes/, eval/ or hil/ (tests/system/firewall_test.cpp
# checks the includes).
sylva_library(system
  SOURCES lio/so3.cpp lio/imu_preintegration.cpp lio/deskew.cpp lio/features.cpp lio/scan_matcher.cpp
          lio/odometry.cpp graph/factors.cpp graph/backend_config.cpp graph/backend.cpp graph/lio_sam.cpp
  LIBS sylva::msgs Eigen3::Eigen
  PRIVATE_LIBS Ceres::ceres GeographicLib::GeographicLib)
