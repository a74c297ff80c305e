# The paper's inputs: the sha256 of the bytes of each parameter file of config/config.yaml, by
# its key. The pipeline scores results against the paper (results/replication.csv, the captions
# with the paper's numbers) only when the study's vehicle and all the mounts have these contents
# (src/hydromount/study.py; paper_notes.md, A26). Written by `python -m hydromount.study --write`;
# tests/test_study.py checks it against the files.
vehicle: {file: params/vehicle_half.yaml, sha256: 34ae7627fb80fa1ab8b5d13a48e7ff1ff18c95743f7051266d9d74bf58a956d1}
mounts:
  approximate: {file: params/mount_D_approximate.yaml, sha256: 939f0ef762223937f684f4aac57b1dc074e9fa9aedf4aa38645b8b04f58c06e6}
  approximate_describing_function: {file: params/mount_D_approximate_describing_function.yaml, sha256: 8ed5cac58308468159bc442d8ed656825fe8e1642a05b644b0f98f7134705414}
  approximate_flow_law: {file: params/mount_D_approximate_flow_law.yaml, sha256: 7d1746a9820a3c69be9e9a7b1726ef40a629642dd7b8376179ea12e6866a0510}
  direct_inversion: {file: params/mount_D_direct_inversion.yaml, sha256: 04ca3fee07e844ea350c4bdc80c54dab7c865e97e7d7d3a91294ce749e266d17}
  fluid: {file: params/mount_D_fluid.yaml, sha256: e8e17549245874f45d5fcd834282d35b01969dbed6bdca80b35f0ddff90297f1}
  quasi_linear: {file: params/mount_quasilinear_D.yaml, sha256: 80121c0fba1bea01a68120c8bc329d3be32e93af8096627b2db77758ebbcd00d}
  rubber: {file: params/mount_rubber.yaml, sha256: 4ed733625e4764568715acbe52097651799b4c18da90165eeb3498c85112b91a}
