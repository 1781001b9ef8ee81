# Shared code, once: configuration, geometry and calibration, statistics, DDS helpers, the scenario
# world model every simulated sensor draws from, evaluation metrics, serial lines.
add_subdirectory(config)
add_subdirectory(app)
add_subdirectory(geometry)
add_subdirectory(stats)
add_subdirectory(dds)
add_subdirectory(scenario)
add_subdirectory(evaluation)
add_subdirectory(io)
