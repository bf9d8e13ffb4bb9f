. "$SRC/tests/bad_inputs/helpers.sh"

# a box on the path ahead, clear of the start: the camera enters it after t = 0; render refuses
# before writing anything, naming the time of the first bad pose
small_scenario | sed 's/duration_s: 0.1/duration_s: 2/' > s.yaml
cat >> s.yaml <<'YAML'
trajectory:
  preset: straight
  speed_mps: 10
  start_speed_mps: 10
  length_m: 100
scene:
  generator: none
  objects:
    - {type: box, min: [8, -3, 0], max: [12, 3, 4], material: brick}
YAML
run_mcvo render s.yaml --out ds
expect_exit 2; expect_err 's\.yaml.*trajectory.*at t = [0-9.]+ s.*inside a solid'; expect_absent ds
