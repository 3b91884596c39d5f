runs:
  - {name: ../../escaped, real: take_007.csv, sim: take_007.csv}
  - {name: "a\nb", real: take_008_vicon.csv, sim: take_007.csv, transform: vicon.yaml}
