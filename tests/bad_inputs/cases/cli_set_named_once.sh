# An error in a --set value names "(or --set)" at most once.
for s in rig.width=-5 duration_s=-1 seed=x lighting=foo trajectory.speed_mps=-1; do
  run_mcvo scenario check "" --set "$s"
  expect_exit 2
  expect_err "key '${s%%=*}'"
  [ "$(grep -o -- '--set' "$ERR" | wc -l)" -le 1 ] || fail "--set named more than once: $(cat "$ERR")"
done
run_mcvo render "" --out o --set rig.width=-5
expect_exit 2
[ "$(grep -o -- '--set' "$ERR" | wc -l)" -le 1 ] || fail "--set named more than once: $(cat "$ERR")"
expect_absent o
