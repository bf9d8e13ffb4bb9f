%%
seed=7
trajectory.preset=slalom
rig.width=320
