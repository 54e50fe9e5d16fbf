# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: person
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 33ab452e5152a67b533f
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 8a061057279955ef8eba
    prepare_s: 1
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 819e39f5548110755016
    prepare_s: 3
  head-30000:
    points: 40331
    triangles: 75004
    source_key: bd2c5cf6793602fa169b
    prepare_s: 9
  head-100000:
    points: 116967
    triangles: 227876
    source_key: a52b00d20f0337b43c63
    prepare_s: 25
