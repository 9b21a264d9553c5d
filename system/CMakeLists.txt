# The system under test. Ground-truth firewall: this library links nothing of ours and includes
# nothing from sim/, scenes/, eval/ or hil/ (tests/system/firewall_test.cpp checks the includes).
sylva_library(system
  SOURCES msgs/time.cpp lio/so3.cpp lio/imu_preintegration.cpp lio/deskew.cpp lio/features.cpp lio/scan_matcher.cpp lio/odometry.cpp
    graph/factors.cpp graph/backend.cpp graph/lio_sam.cpp
  LIBS Eigen3::Eigen
  PRIVATE_LIBS Ceres::ceres GeographicLib::GeographicLib)
