# Reading configuration: the one strict YAML reader (file:line:key in every error) and ConfigError.
sylva_library(config
  SOURCES yaml_document.cpp yaml_config.cpp
  LIBS yaml-cpp Eigen3::Eigen)
