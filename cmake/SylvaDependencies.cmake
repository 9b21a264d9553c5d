# Every dependency is a Debian package installed by scripts/setup.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(embree 3 REQUIRED)
find_package(mujoco REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres 2.1 REQUIRED)  # the SLAM back end
find_package(SQLite3 REQUIRED)    # sweep results (SQLite::SQLite3)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)  # headless rendering: EGL + Mesa
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(PNG REQUIRED)       # dataset images (PNG::PNG), written at zlib's fastest level
# GeographicLib (Debian ships a find module, not a config): WGS84 <-> ECEF <-> local ENU.
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
set_target_properties(GeographicLib::GeographicLib PROPERTIES IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")
