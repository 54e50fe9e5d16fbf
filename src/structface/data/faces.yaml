# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: head-5000
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 24b513a381c0c227a214
    prepare_s: 2
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 5d371ee916141658c787
    prepare_s: 3
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 3fbd7c929e8aee510274
    prepare_s: 9
  head-30000:
    points: 40331
    triangles: 75004
    source_key: b080057078528dd4d891
    prepare_s: 30
  head-100000:
    points: 116967
    triangles: 227876
    source_key: 65b6c3f5e69e671ed2d9
    prepare_s: 74
