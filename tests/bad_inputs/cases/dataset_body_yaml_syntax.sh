. "$SRC/tests/bad_inputs/helpers.sh"
# body.yaml that is not YAML
make_euroc ds
printf 'illuminators: [\n' > ds/mav0/body.yaml
snapshot ds
run_mcvo run ds --out out
expect_exit 2; expect_err 'mav0/body\.yaml:[0-9]+: .*syntax'; expect_absent out; expect_unchanged ds
