# Evaluation, by job; each folder a library, arrows only downwards:
#   cli -> report, study, drive -> scenario -> config;  drive -> metrics -> config
add_subdirectory(config)
add_subdirectory(metrics)
add_subdirectory(scenario)
add_subdirectory(drive)
add_subdirectory(study)
add_subdirectory(report)
add_subdirectory(cli)
