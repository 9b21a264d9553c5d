# Reports: a run's or a study's HTML page, plotted by sylva_report.py (found in the source tree).
sylva_library(report
  SOURCES report.cpp
  PRIVATE_LIBS fmt::fmt)
target_compile_definitions(sylva_report PRIVATE SYLVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
