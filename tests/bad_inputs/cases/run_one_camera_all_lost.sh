# A one-camera run has no stereo depth and loses every frame: exit 3 and the reason, not exit 0.
render_tiny ds --set rig.width=160 --set rig.height=120 --set duration_s=0.5
run_mcvo run ds --out vo --cameras 0 --quiet
expect_exit 3
expect_err "no pose estimated: every one of the 10 frames was lost"
