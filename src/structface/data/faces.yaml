# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: head-5000
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: a59405cf49de94c719fc
    prepare_s: 2
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 8a5f1d3eed0f00434fc3
    prepare_s: 4
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 8f0c70837ab2f743e733
    prepare_s: 11
  head-30000:
    points: 40331
    triangles: 75004
    source_key: 0101f88ed2051ee77726
    prepare_s: 38
  head-100000:
    points: 116967
    triangles: 227876
    source_key: 44d1d630153700222fb2
    prepare_s: 84
