# Inputs of the pipeline. Point these at your own files to rerun every study on your vehicle/mount.
vehicle: params/vehicle_half.yaml
mounts:
  rubber: params/mount_rubber.yaml
  quasi_linear: params/mount_quasilinear_D.yaml
paper_results: data/paper_results.yaml
