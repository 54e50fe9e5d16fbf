# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: person
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: b1c4ffa7cfb01ea642e1
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: eb63e09f2b61947a3086
    prepare_s: 2
  head-5000:
    points: 10475
    triangles: 15708
    source_key: faa4bdf52ed81d0aa029
    prepare_s: 5
  head-30000:
    points: 40331
    triangles: 75004
    source_key: acc9aede9c6d24173c38
    prepare_s: 14
  head-100000:
    points: 116967
    triangles: 227876
    source_key: b1e88c97231c2be060f2
    prepare_s: 32
