# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: person
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 6f82d8530bca0fc9f830
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 1bf1d20f33f4d9e8b9ec
    prepare_s: 1
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 669cb78251d9d203b144
    prepare_s: 3
  head-30000:
    points: 40331
    triangles: 75004
    source_key: 91c1a65b727b734f0400
    prepare_s: 9
  head-100000:
    points: 116967
    triangles: 227876
    source_key: d8ce6769392dbb01bbaa
    prepare_s: 25
