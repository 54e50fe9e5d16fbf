# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: person
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: ef80bddd24ea315c78a9
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: d10ea59466f78b9306f1
    prepare_s: 1
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 69cf4f5423d059bb8cf5
    prepare_s: 3
  head-30000:
    points: 40331
    triangles: 75004
    source_key: e4e1b514bff5cf5403f7
    prepare_s: 9
  head-100000:
    points: 116967
    triangles: 227876
    source_key: ea7674c6bac2c7e1e8c9
    prepare_s: 27
