# Scoring tests that need more than the harness library: the VO's own frames.csv scored by the
# harness (the stage/segment contract, core/tracking_contract.hpp), and the command line
# (mcvo run's KITTI poses.txt against the devkit's definition; render -> run -> eval from disk).
mcvo_add_test(mcvo_scoring_tests PREFIX scoring.
  SOURCES tracking_contract_test.cpp
  LIBS mcvo::vo mcvo::harness)

mcvo_add_test(mcvo_scoring_cli_tests PREFIX scoring.
  SOURCES cli_scoring_test.cpp
  LIBS mcvo::core nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_definitions(mcvo_scoring_cli_tests PRIVATE MCVO_BINARY="$<TARGET_FILE:mcvo>")
add_dependencies(mcvo_scoring_cli_tests mcvo)

# Renders and runs the VO three times per lighting (about 2 minutes each on 2 busy cores).
mcvo_add_test(mcvo_scoring_disk_tests PREFIX scoring.
  SOURCES disk_memory_test.cpp
  LIBS mcvo::renderer mcvo::sim mcvo::vo mcvo::harness)
target_compile_definitions(mcvo_scoring_disk_tests PRIVATE MCVO_BINARY="$<TARGET_FILE:mcvo>")
add_dependencies(mcvo_scoring_disk_tests mcvo)
