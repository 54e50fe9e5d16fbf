# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: person
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 51789f02eba5d5e1b06c
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 9467adb51c80cdfaec65
    prepare_s: 1
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 5974479fdaa2e8e2bc7d
    prepare_s: 3
  head-30000:
    points: 40331
    triangles: 75004
    source_key: 924bc0ba9a65a39ac621
    prepare_s: 10
  head-100000:
    points: 116967
    triangles: 227876
    source_key: 956e2948f7739c77bf8f
    prepare_s: 29
