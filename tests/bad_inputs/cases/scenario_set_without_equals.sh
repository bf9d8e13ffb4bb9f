# --set without '=': named as --set with the assignment
run_mcvo scenario check "" --set duration_s
expect_exit 2; expect_err '--set.*duration_s.*key\.path=value'
