# `mcvo run DS --out EXP --config EXP/vo.yaml`: replacing EXP would delete the config: refused.
render_tiny ds
mkdir exp && echo "tracker: {}" > exp/vo.yaml
snapshot exp
run_mcvo run ds --out exp --config exp/vo.yaml
expect_exit 2
expect_err "holds the input 'exp/vo.yaml'"
expect_unchanged exp
