# Scoring tests that need more than the harness library: the VO's own frames.csv scored by the
# harness (the stage/segment contract, core/tracking_contract.hpp).
mcvo_add_test(mcvo_scoring_tests PREFIX scoring.
  SOURCES tracking_contract_test.cpp
  LIBS mcvo::vo mcvo::harness)
