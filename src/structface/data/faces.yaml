# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: person
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 0d933cd8dce9bcdc05fc
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 65453c88522baeb33327
    prepare_s: 1
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 88576ad09c0cda0104fd
    prepare_s: 3
  head-30000:
    points: 40331
    triangles: 75004
    source_key: 2b0029236e51c328ae12
    prepare_s: 9
  head-100000:
    points: 116967
    triangles: 227876
    source_key: b8281ccc440ab838244a
    prepare_s: 25
