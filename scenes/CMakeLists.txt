sylva_library(scenes
  SOURCES forest.cpp stand.cpp materials.cpp terrain_generator.cpp tree_builder.cpp
          generator.cpp scene_file.cpp mjcf.cpp topdown.cpp
  LIBS sylva::random Eigen3::Eigen
  PRIVATE_LIBS nlohmann_json::nlohmann_json fmt::fmt PkgConfig::CAIRO)
